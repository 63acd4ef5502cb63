"""Reading an apogee output: which output a file holds (a key of fields.READ) in whichever format
(CSV, JSON, JSON Lines; `-` is standard input), turned into an items.Output so that the pictures
never see a format. JSON names its kind in meta.schema; CSV has no meta and is told by its header
(read_csv.py); a JSON Lines file of samples has no meta either (read_json.py)."""

import sys

from .errors import InputError
from .read_csv import parse_csv
from .read_json import parse_json


def read_text(path):
    """The text of a file, or of standard input for `-`."""
    try:
        if path == "-":
            data = sys.stdin.buffer.read()
        else:
            with open(path, "rb") as f:
                data = f.read()
    except OSError as e:
        raise InputError(f"{path}: cannot read it ({e.strerror})") from None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        raise InputError(f"{path}: not text (an apogee output is UTF-8 CSV, JSON or JSON Lines)") \
            from None


def parse(text, name, path=None, spec=None):
    """The Output of an output's text; name says where it came from in messages, path is the file
    (relative paths in its meta start there), spec (--spec FILE) replaces the meta's."""
    stripped = text.lstrip()
    if not stripped:
        raise InputError(f"{name}: empty: no apogee output in it")
    try:
        if stripped[0] in "{[":
            return parse_json(stripped, name, path, spec)
        return parse_csv(text, name, spec)
    except InputError as e:
        message = str(e)
        raise InputError(message if message.startswith(name) else f"{name}: {message}") from None


def read_output(path, spec=None):
    """The Output the file at path holds (`-`: standard input)."""
    name = "standard input" if path == "-" else path
    return parse(read_text(path), name, None if path == "-" else path, spec)
