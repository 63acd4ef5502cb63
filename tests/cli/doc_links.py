#!/usr/bin/env python3
"""Every link of the documentation resolves (docs/dev/testing.md, "Documentation").

In README.md and docs/**/*.md: every relative markdown link ([text](path), ![alt](path),
[label]: path) names an existing file or folder, and its #anchor a heading of the target (GitHub's
slugs); every repository path cited in the text (docs/..., src/..., include/..., tests/...,
configs/..., scripts/..., bench/..., fuzz/..., cmake/...) exists. In the code (src/, include/,
tests/, scripts/, bench/, fuzz/, CMakeLists.txt) every docs/... file cited exists, so a page moved
or renamed cannot leave a comment pointing nowhere.

Usage: python3 doc_links.py SOURCE_ROOT (test_doc_links.sh). Exit 0: pass; 1: fail (each broken
link printed). docs_check.py shares doc_files().
"""

import os
import re
import sys

CITED_ROOTS = ("docs", "src", "include", "tests", "configs", "scripts", "bench", "fuzz", "cmake")
CODE_ROOTS = ("src", "include", "tests", "scripts", "bench", "fuzz", "CMakeLists.txt", ".ci")
# A cited path: a root folder, then path characters; what follows a placeholder (<case>, LAYER,
# *.cpp) is not a file name and is not checked.
CITED = re.compile(r"(?<![\w./-])((?:%s)/[\w./*<>{}-]*)" % "|".join(CITED_ROOTS))
PLACEHOLDER = re.compile(r"[<>*{}]|\bLAYER\b|\.\.\.")
LINK = re.compile(r"!?\[(?:[^\]\\]|\\.)*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
REF_LINK = re.compile(r"^\s{0,3}\[[^\]]+\]:\s*<?(\S+?)>?(?:\s+.*)?$")
# Folders a run creates (fuzz/crashes/: scripts/fuzz's new crash inputs), cited before they exist.
GENERATED = ("fuzz/crashes/",)
FENCE = re.compile(r"^\s*(```|~~~)")
CODE_DOC = re.compile(r"(?<![\w/])docs/[\w./-]+\.md")


def doc_files(root):
    """README.md and every page under docs/, in a fixed order."""
    files = [os.path.join(root, "README.md")]
    for folder, _, names in os.walk(os.path.join(root, "docs")):
        files += [os.path.join(folder, n) for n in sorted(names) if n.endswith(".md")]
    return files


def slug(heading):
    """GitHub's anchor of a heading: lower case, markup and punctuation dropped, spaces to -."""
    text = re.sub(r"`([^`]*)`", r"\1", heading.strip().lower())
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", text)
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(path, cache={}):
    if path not in cache:
        seen, result, in_fence = {}, set(), False
        for line in open(path, encoding="utf-8"):
            if FENCE.match(line):
                in_fence = not in_fence
            m = None if in_fence else re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
            if m:
                base = slug(m.group(1))
                n = seen.get(base, 0)
                seen[base] = n + 1
                result.add(base if n == 0 else f"{base}-{n}")
            for a in re.findall(r'<a\s+(?:name|id)="([^"]+)"', line):
                result.add(a)
        cache[path] = result
    return cache[path]


def prose_lines(path):
    """(first line number, text) of each paragraph outside fenced blocks, its lines joined by
    blanks (a link may break across lines), inline code kept (paths are cited in it)."""
    in_fence, start, lines = False, 0, []
    for n, line in enumerate(open(path, encoding="utf-8"), 1):
        line = line.rstrip("\n")
        if FENCE.match(line) or in_fence or not line.strip():
            if lines:
                yield start, " ".join(lines)
            lines = []
            if FENCE.match(line):
                in_fence = not in_fence
            continue
        if REF_LINK.match(line) or line.lstrip().startswith(("|", "#")):
            if lines:
                yield start, " ".join(lines)
            yield n, line
            lines = []
            continue
        if not lines:
            start = n
        lines.append(line.strip())
    if lines:
        yield start, " ".join(lines)


def check_link(root, path, target):
    if re.match(r"^[a-z][a-z0-9+.-]*:", target):  # http:, https:, mailto:
        return None
    file_part, _, anchor = target.partition("#")
    dest = path if not file_part else os.path.normpath(
        os.path.join(os.path.dirname(path), file_part))
    if not os.path.exists(dest):
        return f"no such file {os.path.relpath(dest, root)}"
    if not os.path.realpath(dest).startswith(os.path.realpath(root) + os.sep):
        return "outside the repository"
    if anchor and dest.endswith(".md") and anchor not in anchors(dest):
        return f"no heading #{anchor} in {os.path.relpath(dest, root)}"
    return None


def check_docs(root):
    errors = []
    for path in doc_files(root):
        rel = os.path.relpath(path, root)
        for n, line in prose_lines(path):
            targets = LINK.findall(line)
            m = REF_LINK.match(line)
            if m:
                targets.append(m.group(1))
            for target in targets:
                why = check_link(root, path, target)
                if why:
                    errors.append(f"{rel}:{n}: link ({target}): {why}")
            for cited in CITED.findall(re.sub(LINK, "", line)):
                if PLACEHOLDER.search(cited):
                    continue
                cited = cited.rstrip(".,:;")
                if cited in GENERATED:
                    continue
                if not os.path.exists(os.path.join(root, cited)):
                    errors.append(f"{rel}:{n}: cited path {cited} does not exist")
    return errors


def check_code(root):
    errors = []
    for top in CODE_ROOTS:
        start = os.path.join(root, top)
        walk = [(root, [], [top])] if os.path.isfile(start) else os.walk(start)
        for folder, _, names in walk:
            for name in sorted(names):
                path = os.path.join(folder, name)
                if "/tests/regression/" in path or name.endswith((".json", ".jsonl", ".csv")):
                    continue  # outputs, which quote the code's strings
                try:
                    text = open(path, encoding="utf-8").read()
                except (UnicodeDecodeError, OSError):
                    continue
                for n, line in enumerate(text.split("\n"), 1):
                    for cited in CODE_DOC.findall(line):
                        if not os.path.isfile(os.path.join(root, cited)):
                            errors.append(f"{os.path.relpath(path, root)}:{n}: cites {cited}, "
                                          "which does not exist")
    return errors


def main():
    root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else ".")
    errors = check_docs(root) + check_code(root)
    for e in errors:
        print("FAIL:", e)
    print(f"{len(doc_files(root))} pages checked, {len(errors)} broken link(s)")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
