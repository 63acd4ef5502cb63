#!/usr/bin/env bash
# Valid but extreme specs (docs/dev/testing.md, "Hardening"): each computes a right answer or fails
# its case with a clear message and exit 4; none prints a negative or non-finite result, none blames
# options the user never gave.
# Usage: bash test_extreme_specs.sh /path/to/apogee /path/to/source_root
# Exit 0: pass; non-zero: fail; 77: skipped.
set -u
APOGEE=${1:?usage: test_extreme_specs.sh APOGEE SOURCE_ROOT}
ROOT=${2:?usage: test_extreme_specs.sh APOGEE SOURCE_ROOT}
[ -x "$APOGEE" ] || { echo "SKIP: $APOGEE is not executable"; exit 77; }
command -v python3 >/dev/null || { echo "SKIP: python3 is needed"; exit 77; }
WORK=$(mktemp -d "${TMPDIR:-/tmp}/apogee-extreme.XXXXXX") || exit 1
trap 'rm -rf "$WORK"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# The exponential atmosphere over r = 2 ... 10 and H = 5 ... 9 km: every case computes (the
# coast used to step far below the ground, where exp(-h/H) overflowed).
"$APOGEE" optimize "$ROOT/tests/regression/exponential/spec.json" --quiet --format csv \
  --set vehicle.mass_ratio=2:10:1 --set atmosphere.scale_height_m=5000:9000:1000 \
  -o "$WORK/exp.csv" 2>"$WORK/exp.err"
rc=$?
[ "$rc" = 0 ] || fail "exponential sweep r 2-10, H 5-9 km: exit $rc ($(head -c 300 "$WORK/exp.err"))"
python3 - "$WORK/exp.csv" <<'PY' || fail "exponential sweep: results"
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 9 * 5 * 3, len(rows)
for r in rows:
    assert r["status"] == "ok", r
    h = float(r["apogee_m"])
    assert math.isfinite(h) and h > 0, r
PY

# Extreme values whose default search bounds are no interval: the constant flow fails (exit 4)
# and says that the default bounds of this case are the problem, not options the user never
# gave; the other strategies are in their places (failed or not), never as a NaN.
for set in vehicle.dry_mass_kg=5e-324 vehicle.drag_coefficient=1e308; do
  "$APOGEE" optimize --set "$set" --set vehicle.mass_ratio=4 --quiet --format csv \
    -o "$WORK/x.csv" 2>"$WORK/x.err"
  rc=$?
  [ "$rc" = 4 ] || fail "$set: exit $rc, expected 4 (the case fails)"
  grep -q "usage error" "$WORK/x.err" && fail "$set: reported as a usage error"
  grep -q "constant_mdot,failed,.*default mass flow bounds" "$WORK/x.csv" ||
    fail "$set: message: $(head -c 300 "$WORK/x.csv")"
  grep -qi "nan" "$WORK/x.csv" "$WORK/x.err" && fail "$set: a NaN printed"
done

# A mass ratio at the next double above 1: no negative altitude or velocity, finite everywhere.
for r in 1.0000001 1.0000000000000002; do
  "$APOGEE" optimize --set vehicle.mass_ratio=$r --quiet --format csv -o "$WORK/r.csv" \
    || fail "mass ratio $r: exit $?"
  python3 - "$WORK/r.csv" <<'PY' || fail "mass ratio $r: negative or non-finite results"
import csv, math, sys
for r in csv.DictReader(open(sys.argv[1])):
    for k in ("burnout_velocity_m_s", "burnout_altitude_m", "coast_altitude_m", "apogee_m"):
        x = float(r[k])
        assert math.isfinite(x) and x >= 0.0, (r["strategy"], k, x)
PY
done

# Options: --max-cases must be a positive count (-1 used to wrap around and lift the limit).
for v in -1 0 1e3; do
  "$APOGEE" optimize --max-cases=$v --quiet -o "$WORK/m.json" 2>"$WORK/m.err"
  rc=$?
  [ "$rc" = 2 ] || fail "--max-cases $v: exit $rc, expected 2"
  [ -e "$WORK/m.json" ] && fail "--max-cases $v: wrote an output"
done

# simulate and curve are bounded like optimize.
for cmd in simulate curve; do
  "$APOGEE" $cmd --set vehicle.mass_ratio=2:10:0.5 --max-cases 10 -o "$WORK/c.out" 2>"$WORK/c.err"
  rc=$?
  [ "$rc" = 2 ] || fail "$cmd --max-cases 10 on 17 cases: exit $rc, expected 2"
  grep -q "the sweep has 17 cases" "$WORK/c.err" || fail "$cmd --max-cases: $(head -c 300 "$WORK/c.err")"
  [ -e "$WORK/c.out" ] && fail "$cmd --max-cases: wrote an output"
done

# simulate and curve write a failed case in its place too (exit 4 at the end), before the
# header is known when the first case fails (the CSV's columns then come from the next case).
# (The first case: constant q without drag, which cannot climb.)
"$APOGEE" simulate "$ROOT/configs/us1976.json" --set vehicle.mass_ratio=4 \
  --set vehicle.drag_coefficient=0,0.9 --format csv -o "$WORK/sf.csv" 2>"$WORK/sf.err"
rc=$?
[ "$rc" = 4 ] || fail "simulate with a failing first case: exit $rc, expected 4"
python3 - "$WORK/sf.csv" <<'PY' || fail "simulate with a failing first case: rows"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
failed = [r for r in rows if r["case"] == "0"]
assert len(failed) == 1 and failed[0]["status"] == "failed" and "constant q needs drag" in failed[0]["error"], failed
ok = [r for r in rows if r["case"] == "1"]
assert len(ok) > 10 and all(r["status"] == "ok" for r in ok), len(ok)
assert float(ok[-1]["h_m"]) > 1e5, ok[-1]
PY

# --set JSON values obey the rules of files: a duplicate key is refused (it used to win last).
"$APOGEE" optimize --set 'vehicle.mass_ratio={"from":2,"to":3,"to":4,"step":1}' --quiet \
  -o "$WORK/d.json" 2>"$WORK/d.err"
rc=$?
[ "$rc" = 2 ] || fail "--set with a duplicate key: exit $rc, expected 2"
grep -q "/vehicle/mass_ratio/to" "$WORK/d.err" && grep -q "duplicate key" "$WORK/d.err" \
  || fail "--set duplicate key: message $(head -c 300 "$WORK/d.err")"

if [ "$failures" -ne 0 ]; then
  echo "$failures check(s) failed"
  exit 1
fi
echo "PASS: extreme specs"
