#!/usr/bin/env python3
"""Every C++ file of the library and the CLI keeps the shape the project asks of it: one concept a
file, said by its opening comment, and small enough to read. Each src/**/*.cpp, src/**/*.hpp and
include/**/*.hpp has at most MAX_LINES lines and begins (after `#pragma once` and blank lines)
with a comment, // or /* ... */, holding at least one sentence (MIN_WORDS words or more), before
any #include or code. A `//!` line is a doc comment of the declaration that follows it, not the
file's opening comment.

The checker first runs on made-up files that break each rule, so that it cannot pass by finding
nothing. Usage: test_file_shape.py SOURCE_ROOT. Exit 0 pass, 1 fail."""
import pathlib
import re
import sys

MAX_LINES = 700
MIN_WORDS = 4


def opening_comment(lines):
    """The text of the file's first comment block, or None when code or a directive comes first."""
    body = [l.strip() for l in lines]
    i = 0
    while i < len(body) and (not body[i] or body[i] == "#pragma once"):
        i += 1
    if i == len(body):
        return None
    if body[i].startswith("//") and not body[i].startswith("//!"):
        text = []
        while i < len(body) and body[i].startswith("//"):
            text.append(body[i][2:])
            i += 1
        return " ".join(text)
    if body[i].startswith("/*"):
        text = []
        while i < len(body):
            text.append(body[i])
            if "*/" in body[i]:
                return " ".join(text).split("*/")[0][2:]
            i += 1
    return None


def problems(name, text):
    """What is wrong with the file `name` of content `text` (empty: nothing)."""
    lines = text.splitlines()
    found = []
    if len(lines) > MAX_LINES:
        found.append(f"{name}: {len(lines)} lines, more than {MAX_LINES}: split it by concept")
    comment = opening_comment(lines)
    if comment is None:
        found.append(f"{name}: does not begin with a comment saying the concept it holds")
    elif len(re.findall(r"[A-Za-z][A-Za-z'-]*", comment)) < MIN_WORDS:
        found.append(f"{name}: its opening comment is not a sentence: {comment.strip()!r}")
    return found


def self_test():
    """The checker finds each broken rule in made-up files, and passes good ones."""
    good = "#pragma once\n// The drag of a rocket: a constant coefficient.\n#include <x>\n"
    cases = {
        "good": (good, 0),
        "good block": ("/* The coast after burnout, in closed form. */\nint x;\n", 0),
        "no comment": ("#pragma once\n#include <string>\n// A comment after the code.\n", 1),
        "code first": ("namespace a {}\n", 1),
        "doc comment": ("#pragma once\n//! A declaration's doc, not the file's.\nint f();\n", 1),
        "too short": ("// Drag.\n#include <x>\n", 1),
        "empty": ("", 1),
        "too long": (good + "int x;\n" * MAX_LINES, 1),
        "at the limit": (good + "int x;\n" * (MAX_LINES - 3), 0),
    }
    wrong = [k for k, (text, n) in cases.items() if len(problems(k, text)) != n]
    if wrong:
        print("the checker itself is wrong on: " + ", ".join(wrong))
        sys.exit(1)


def main():
    self_test()
    root = pathlib.Path(sys.argv[1])
    files = sorted(list((root / "src").rglob("*.cpp")) + list((root / "src").rglob("*.hpp")) +
                   list((root / "include").rglob("*.hpp")))
    if len(files) < 100:
        print(f"only {len(files)} files found under {root}/src and {root}/include: wrong root?")
        sys.exit(1)
    bad = []
    for f in files:
        bad += problems(str(f.relative_to(root)), f.read_text(encoding="utf-8"))
    for line in bad:
        print(line)
    print(f"{len(files)} files checked, {len(bad)} problems")
    sys.exit(1 if bad else 0)


main()
