#!/usr/bin/env python3
"""Every JSON name and CLI name of a strategy is spelt in one file under src/ and include/: the
registry (src/case/strategy.cpp). Everything else reads it (info(s).json_name, .cli_name,
strategy_id(s)), so renaming or adding a strategy is one row.

Scans the C++ string literals of src/ and include/ (comments and #include lines aside) for the
strategies' names; the spec key "thrust_curve" (engine.thrust_curve, the motor file) is a key of
the spec, not the strategy's name, and is allowed where it is written as that key.
Usage: test_strategy_names.py SOURCE_ROOT. Exit 0 pass, 1 fail."""
import pathlib
import re
import sys

root = pathlib.Path(sys.argv[1])
registry = root / "src/case/strategy.cpp"
names = ["constant_q", "constant-q", "constant_mdot", "constant-mdot", "thrust-curve",
         "thrust_curve_best_time_scale"]
whole = ['"optimal"', '"thrust_curve"']  # these only as whole literals (English word, spec key)
# The spec's key engine.thrust_curve: in the schema's row, and quoted inside messages.
spec_key = re.compile(r'engine\.thrust_curve|\\"thrust_curve\\"|\.key = "thrust_curve"')
literal = re.compile(r'"(?:[^"\\]|\\.)*"')

def code_of(line):
    """The line without its trailing // comment (a // inside a string literal is code)."""
    in_string = False
    i = 0
    while i < len(line):
        c = line[i]
        if in_string and c == "\\":
            i += 2
            continue
        if c == '"':
            in_string = not in_string
        elif not in_string and line.startswith("//", i):
            return line[:i]
        i += 1
    return line

bad = []
seen_in_registry = set()
for path in sorted(list(root.glob("src/**/*.cpp")) + list(root.glob("src/**/*.hpp")) +
                   list(root.glob("include/**/*.hpp"))):
    for n, line in enumerate(path.read_text().splitlines(), 1):
        stripped = line.strip()
        if stripped.startswith(("//", "#include")):
            continue
        checked = spec_key.sub("", code_of(line))
        for lit in literal.findall(checked):
            found = [x for x in names if re.search(r"(?<![\w.-])" + re.escape(x) + r"(?![\w-])", lit)]
            found += [w for w in whole if lit == w]
            if not found:
                continue
            if path == registry:
                seen_in_registry.update(found)
            else:
                bad.append(f"{path.relative_to(root)}:{n}: {', '.join(found)} in {lit[:80]}")
if bad:
    print("FAIL: strategy names spelt outside the registry (src/case/strategy.cpp):")
    print("\n".join(bad))
    sys.exit(1)
missing = [x for x in ["constant_q", "constant-q", "constant_mdot", "constant-mdot", "thrust-curve",
                       '"optimal"', '"thrust_curve"'] if x not in seen_in_registry]
if missing:
    print(f"FAIL: the registry does not spell {missing}: the scan is broken")
    sys.exit(1)
print("PASS: every strategy name is spelt in the registry only")
