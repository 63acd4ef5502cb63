#!/usr/bin/env bash
# Large tables (docs/theory/goddard.md, "Fine tables"): a Cd(Mach) table of 100000 rows costs a case a
# few seconds, not minutes. A table of 100000 rows on one line gives the apogees of the two-row
# table of the same line (every strategy, within the two runs' error estimates: the adaptive
# steps differ by round-off of the interpolation); 100000 rows of a curve (98083 kinks) fly every
# strategy, the optimal program taking the table as the smooth curve it samples. The timeouts are
# generous (a case takes about 1 s and 3 s on a shared core); the work is not timed otherwise.
#   bash test_scale.sh /path/to/apogee /path/to/source_root
set -u
APOGEE=$(realpath "${1:?usage: test_scale.sh APOGEE SOURCE_ROOT}")
ROOT=$(realpath "${2:?usage: test_scale.sh APOGEE SOURCE_ROOT}")
[ -x "$APOGEE" ] || { echo "SKIP: $APOGEE is not executable"; exit 77; }
command -v python3 >/dev/null || { echo "SKIP: python3 is needed to write and read the JSON"; exit 77; }
WORK=$(mktemp -d "${TMPDIR:-/tmp}/apogee-scale.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# configs/us1976.json at r = 4 with Cd = 0.3 + 0.05 M: 2 rows, 100000 rows of the same line, and
# 100000 rows of the curve 0.3 + 0.2 exp(-(M - 1.2)^2), Mach 0 to 6.
python3 - "$ROOT" "$WORK" <<'PY' || fail "writing the specs"
import json, math, sys
root, work = sys.argv[1], sys.argv[2]
spec = json.load(open(f"{root}/configs/us1976.json"))
spec["vehicle"]["mass_ratio"] = 4
n = 100000
mach = [6.0 * i / (n - 1) for i in range(n)]
for name, table in {"line2": {"mach": [0, 6], "cd": [0.3, 0.6]},
                    "line": {"mach": mach, "cd": [0.3 + 0.05 * m for m in mach]},
                    "curve": {"mach": mach,
                              "cd": [0.3 + 0.2 * math.exp(-(m - 1.2) ** 2) for m in mach]}}.items():
    spec["vehicle"]["drag_coefficient"] = table
    json.dump(spec, open(f"{work}/{name}.json", "w"))
PY
for name in line2 line curve; do
  timeout 120 "$APOGEE" optimize "$WORK/$name.json" -o "$WORK/$name.out.json" 2>"$WORK/$name.err" ||
    fail "$name: exit $? ($(head -c 300 "$WORK/$name.err"))"
done
python3 - "$WORK" <<'PY' || fail "the large tables' apogees"
import json, sys
w = sys.argv[1]
case = {n: json.load(open(f"{w}/{n}.out.json"))["cases"][0] for n in ("line2", "line", "curve")}
for n, c in case.items():
    assert c["status"] == "ok", (n, c.get("error"))
for s in ("constant_q", "constant_mdot", "optimal"):
    a, b = case["line2"][s], case["line"][s]
    gap = abs(a["apogee_m"] - b["apogee_m"])
    tol = abs(a["apogee_error_estimate_m"]) + abs(b["apogee_error_estimate_m"])
    print(f"{s}: 2 rows {a['apogee_m']:.6f} m, 100000 rows {b['apogee_m']:.6f} m, "
          f"gap {gap:.2e} m within {tol:.2e} m")
    assert gap <= tol, (s, gap, tol)
    assert case["curve"][s]["apogee_m"] > 0, s
print("curve: optimal by", case["curve"]["optimal"]["method"], case["curve"]["optimal"]["apogee_m"])
PY
[ "$failures" -eq 0 ] && echo "PASS" || { echo "$failures failure(s)"; exit 1; }
