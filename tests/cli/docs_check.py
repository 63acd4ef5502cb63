#!/usr/bin/env python3
"""The documentation says what the tool prints (docs/dev/testing.md, "Documentation").

1. The tables of docs/reference/outputs.md between `<!-- fields OUTPUT -->` and
   `<!-- end fields -->` are what `apogee fields OUTPUT` prints, byte for byte (--update rewrites
   them from the binary).
2. Every shell example of README.md and docs/**/*.md (a fence tagged sh, bash, shell or console,
   or an untagged one whose first line is a command) is preceded by a marker line:
   `<!-- illustrative -->` (not run: a recipe for another machine, a command of the set-up, an
   abridged output) or `<!-- runnable -->`, which this test runs (`<!-- runnable exit=N rtol=R
   -->`: see below). An unmarked example fails the test.
   A runnable example runs in a scratch folder that holds the repository's configs/ and tests/,
   with `apogee` on PATH the binary under test, each command through bash. Lines starting
   with `$ ` are commands (a trailing backslash continues one), the lines after a command up to
   the next are what it prints (stdout then stderr, as a terminal shows them when stderr is
   written last); an example without `$ ` lines is all commands, their output not checked. Each
   command must exit 0; exit=N: the last command N, exit=A,B,...: each command its own. Output matches line
   by line, runs of blanks as one blank; numbers (not inside a word) match within 1e-9 of their
   size (another build's round-off moves the paper's model by 1e-13), or with rtol=R within R of
   their size or one unit of their last printed digit (the other models' flat optima move by up
   to 1e-4 with the build, tests/regression/README.md, and a rounded number by a unit), the rest
   exactly; an
   expected line `...` stands for any number of lines, an expected line ending in `...` for any
   line that starts with what precedes it.

Usage: python3 docs_check.py APOGEE SOURCE_ROOT [--update]. Exit 0 pass, 1 fail.
"""

import os
import re
import shutil
import subprocess
import sys
import tempfile

from doc_links import doc_files  # the pages: README.md and docs/**/*.md

FIELDS_OUTPUTS = ("optimize", "simulate", "simulate-summary", "curve", "dispersion",
                  "dispersion-samples", "size")
FIELDS_BEGIN = re.compile(r"^<!-- fields ([\w-]+) -->$")
FIELDS_END = "<!-- end fields -->"
FENCE = re.compile(r"^(\s*)(```+|~~~+)\s*([\w-]*)")
SHELL_TAGS = ("sh", "bash", "shell", "console")
MARKER = re.compile(r"^<!--\s*(illustrative|runnable)((?:\s+\w+=[\w.,+-]+)*)\s*-->$")
NUMBER = re.compile(r"(?<![A-Za-z_\d.])-?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?(?![A-Za-z_])")


# ---- 1. The outputs' tables ----------------------------------------------------------------


def fields_of(apogee, output):
    return subprocess.run([apogee, "fields", output], check=True, capture_output=True,
                          text=True).stdout


def check_fields(apogee, root, update):
    path = os.path.join(root, "docs", "reference", "outputs.md")
    lines = open(path, encoding="utf-8").read().split("\n")
    out, errors, seen, i = [], [], [], 0
    while i < len(lines):
        out.append(lines[i])
        m = FIELDS_BEGIN.match(lines[i])
        i += 1
        if not m:
            continue
        output = m.group(1)
        seen.append(output)
        end = i
        while end < len(lines) and lines[end] != FIELDS_END:
            end += 1
        if end == len(lines):
            errors.append(f"outputs.md: <!-- fields {output} --> has no {FIELDS_END}")
            break
        documented = "\n".join(lines[i:end])
        printed = fields_of(apogee, output).rstrip("\n")
        if documented.strip("\n") != printed:
            errors.append(f"outputs.md: the table of `apogee fields {output}` differs from what "
                          "it prints (run tests/cli/docs_check.py APOGEE ROOT --update)")
        out += ["", printed, ""]
        i = end
    for output in FIELDS_OUTPUTS:
        if output not in seen:
            errors.append(f"outputs.md: no table of `apogee fields {output}`")
    if update:
        open(path, "w", encoding="utf-8").write("\n".join(out))
        return []
    return errors


# ---- 2. The examples ----------------------------------------------------------------------


def shell_blocks(path):
    """(line of the fence, marker or None, body lines) of each shell example in a page."""
    lines = open(path, encoding="utf-8").read().split("\n")
    i = 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        indent, fence, tag = m.groups()
        end = i + 1
        while end < len(lines) and not lines[end].strip().startswith(fence):
            end += 1
        body = [line[len(indent):] if line.startswith(indent) else line.lstrip()
                for line in lines[i + 1:end]]
        first = next((line for line in body if line.strip()), "")
        if tag in SHELL_TAGS or (not tag and re.match(r"^(\$ |apogee |scripts/)", first)):
            before = next((lines[j].strip() for j in range(i - 1, -1, -1) if lines[j].strip()),
                          "")
            yield i + 1, MARKER.match(before), body
        i = end + 1


def parse_example(body):
    """[(command, [expected lines])]; commands joined across trailing backslashes."""
    prompted = any(line.startswith("$ ") for line in body)
    steps, pending = [], None
    for line in body:
        if pending is not None:
            pending += "\n" + line
            if not line.endswith("\\"):
                steps.append((pending, []))
                pending = None
        elif (line.startswith("$ ") if prompted else line.strip() and
              not line.lstrip().startswith("#")):
            command = line[2:] if prompted else line
            if command.endswith("\\"):
                pending = command
            else:
                steps.append((command, []))
        elif prompted and steps:
            steps[-1][1].append(line)
    return steps, prompted


def tokens(line):
    """The line as text and numbers: [("t", text) | ("n", value, unit of its last digit)]."""
    result, at = [], 0
    line = re.sub(r"\s+", " ", line.strip())
    for m in NUMBER.finditer(line):
        if m.start() > at:
            result.append(("t", line[at:m.start()]))
        mantissa, _, exponent = m.group(0).lower().partition("e")
        unit = 10.0 ** (int(exponent or 0) - len(mantissa.partition(".")[2]))
        result.append(("n", float(m.group(0)), unit))
        at = m.end()
    if at < len(line):
        result.append(("t", line[at:]))
    return result


def same_token(expected, actual, rtol):
    """rtol None: 1e-9 of the size; else rtol of it or one unit of the last printed digit."""
    if expected[0] != actual[0]:
        return False
    if expected[0] == "t":
        return expected[1] == actual[1]
    tolerance = 1e-9 * abs(expected[1]) if rtol is None else max(rtol * abs(expected[1]),
                                                                  expected[2] * (1 + 1e-9))
    return abs(expected[1] - actual[1]) <= tolerance


def line_matches(expected, actual, rtol):
    if expected.endswith("..."):
        want = tokens(expected[:-3])
        got = tokens(actual)
        if len(got) < len(want):
            return False
        if want and want[-1][0] == "t" and got[len(want) - 1][0] == "t":
            return (all(same_token(w, g, rtol) for w, g in zip(want[:-1], got)) and
                    got[len(want) - 1][1].startswith(want[-1][1]))
        return all(same_token(w, g, rtol) for w, g in zip(want, got))
    want, got = tokens(expected), tokens(actual)
    return len(want) == len(got) and all(same_token(w, g, rtol) for w, g in zip(want, got))


def output_matches(expected, actual, rtol):
    """Expected lines against actual ones, `...` lines standing for any number of lines."""
    expected = [line for line in expected if line.strip()]
    actual = [line for line in actual if line.strip()]
    memo = {}

    def match(i, j):
        if (i, j) not in memo:
            if i == len(expected):
                memo[(i, j)] = j == len(actual)
            elif expected[i].strip() == "...":
                memo[(i, j)] = match(i + 1, j) or (j < len(actual) and match(i, j + 1))
            else:
                memo[(i, j)] = (j < len(actual) and line_matches(expected[i], actual[j], rtol) and
                                match(i + 1, j + 1))
        return memo[(i, j)]

    return match(0, 0)


def scratch(apogee, root):
    work = tempfile.mkdtemp(prefix="apogee-docs.")
    os.mkdir(os.path.join(work, "bin"))
    os.symlink(os.path.abspath(apogee), os.path.join(work, "bin", "apogee"))
    for folder in ("configs", "tests"):
        os.symlink(os.path.join(root, folder), os.path.join(work, folder))
    return work


def run_example(work, rel, line, options, body):
    rtol = float(options["rtol"]) if "rtol" in options else None
    steps, prompted = parse_example(body)
    exits = [int(e) for e in options.get("exit", "0").split(",")]
    if len(exits) == 1:
        exits = [0] * (len(steps) - 1) + exits
    if len(exits) != len(steps):
        return [f"{rel}:{line}: exit= gives {len(exits)} codes for {len(steps)} commands"]
    env = dict(os.environ, PATH=os.path.join(work, "bin") + os.pathsep + os.environ["PATH"])
    errors = []
    for (command, expected), want in zip(steps, exits):
        run = subprocess.run(["bash", "-c", command], cwd=work, env=env, capture_output=True,
                             text=True, timeout=600)
        printed = (run.stdout + run.stderr).split("\n")
        where = f"{rel}:{line}: `{command.splitlines()[0][:80]}`"
        if run.returncode != want:
            errors.append(f"{where}: exit {run.returncode}, not {want}: "
                          f"{run.stderr.strip()[:300]}")
        elif prompted and not output_matches(expected, printed, rtol):
            errors.append(f"{where}: prints what the page does not say:\n" +
                          "\n".join("    " + p for p in printed[:40]))
    return errors


def check_examples(apogee, root):
    errors, ran, illustrative = [], 0, 0
    work = scratch(apogee, root)
    try:
        for path in doc_files(root):
            rel = os.path.relpath(path, root)
            for line, marker, body in shell_blocks(path):
                if not marker:
                    errors.append(f"{rel}:{line}: a shell example neither <!-- runnable --> nor "
                                  "<!-- illustrative -->")
                elif marker.group(1) == "illustrative":
                    illustrative += 1
                else:
                    ran += 1
                    options = dict(o.split("=") for o in marker.group(2).split())
                    errors += run_example(work, rel, line, options, body)
    finally:
        shutil.rmtree(work)
    print(f"{ran} examples run, {illustrative} illustrative")
    return errors


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    apogee, root = sys.argv[1], os.path.abspath(sys.argv[2])
    update = "--update" in sys.argv[3:]
    errors = check_fields(apogee, root, update)
    if not update:
        errors += check_examples(apogee, root)
    for e in errors:
        print("FAIL:", e)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
