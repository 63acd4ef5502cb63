"""Where a picture goes: its format, told by its name (.png or .svg)."""

import os

from .errors import InputError

FORMATS = ("png", "svg")


def picture_format(path):
    fmt = os.path.splitext(path)[1].lower().lstrip(".")
    if fmt not in FORMATS:
        raise InputError(f"-o {path}: write .png or .svg")
    return fmt


def default_output(path):
    """The first input's name with .png, in the current directory (plot.png for -)."""
    stem = "plot" if path == "-" else os.path.splitext(os.path.basename(path))[0]
    return stem + ".png"
