#!/usr/bin/python3
"""Checks the text of a picture scripts/plot wrote as SVG (svg.fonttype 'none': each label,
title, tick and legend entry is a <text> element).

    svg_texts.py FILE.svg EXPECT...

EXPECT is TEXT (some text element contains TEXT), N*TEXT (exactly N elements are TEXT) or !TEXT
(no element contains TEXT). Whitespace is compared normalised. Exit 0 when all hold, else 1
with the ones that do not and the texts found."""
import sys
import xml.etree.ElementTree as ET


def texts(path):
    found = []
    for element in ET.parse(path).iter("{http://www.w3.org/2000/svg}text"):
        found.append(" ".join("".join(element.itertext()).split()))
    return found


def holds(expect, found):
    if expect.startswith("!"):
        return not any(expect[1:] in t for t in found)
    count, star, text = expect.partition("*")
    if star and count.isdigit():
        return sum(t == text for t in found) == int(count)
    return any(expect in t for t in found)


def main():
    path, expects = sys.argv[1], sys.argv[2:]
    try:
        found = texts(path)
    except (OSError, ET.ParseError) as e:
        print(f"{path}: not an SVG ({e})")
        return 1
    missing = [e for e in expects if not holds(" ".join(e.split()), found)]
    if missing:
        words = sorted({t for t in found if not t.replace(".", "").replace("−", "").isdigit()})
        print(f"{path}: does not hold: {missing}; its texts: {words}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
