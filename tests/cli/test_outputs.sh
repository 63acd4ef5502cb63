#!/usr/bin/env bash
# Each output described once: the CSV and the JSON of `optimize` say the same of every strategy
# (loads, flyable, the limits that bind and those broken, the status, the apogee) on every
# regression spec and on a motor under limits; and `--format table` for people: for every
# subcommand, with a failed strategy in its place, the default on a terminal and never in a pipe.
# Usage: bash test_outputs.sh /path/to/apogee /path/to/source_root
set -u
APOGEE=${1:?usage: test_outputs.sh APOGEE SOURCE_ROOT}
ROOT=${2:?usage: test_outputs.sh APOGEE SOURCE_ROOT}
WORK=$(mktemp -d "${TMPDIR:-/tmp}/apogee-outputs.XXXXXX") || exit 1
trap 'rm -rf "$WORK"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
cd "$ROOT" || exit 1

# The CSV's loads and limits equal the JSON's, strategy by strategy (the motor's best time scale:
# its own CSV row against the JSON's best_time_scale object).
pairs=()
for dir in tests/regression/*/; do
  pairs+=("${dir}expected.json" "${dir}expected.csv")
done
motor=(configs/motor_m1670.json --set vehicle.max_acceleration_g=10
       --set vehicle.max_dynamic_pressure_Pa=150000)
"$APOGEE" optimize "${motor[@]}" --quiet -o "$WORK/motor.json" &&
  "$APOGEE" optimize "${motor[@]}" --quiet --format csv -o "$WORK/motor.csv" ||
  fail "optimize on the motor spec"
pairs+=("$WORK/motor.json" "$WORK/motor.csv")
python3 - "${pairs[@]}" <<'PY' || fail "CSV and JSON disagree"
import csv, json, sys
args = sys.argv[1:]
checked = 0
for jpath, cpath in zip(args[::2], args[1::2]):
    rows = {(r["case"], r["strategy"]): r for r in csv.DictReader(open(cpath))}
    for c in json.load(open(jpath))["cases"]:
        objects = [(k, c[k]) for k in ("constant_q", "constant_mdot", "optimal", "thrust_curve")
                   if k in c]
        if "thrust_curve" in c:
            objects.append(("thrust_curve_best_time_scale", c["thrust_curve"]["best_time_scale"]))
        for name, o in objects:
            row = rows.pop((str(c["case"]), name))
            def same(column, value):
                text = "" if value is None else ("true" if value is True else "false" if value is False
                                                 else ";".join(value) if isinstance(value, list)
                                                 else repr(value) if isinstance(value, float) else str(value))
                if isinstance(value, float) and row[column] != "":
                    assert float(row[column]) == value, (cpath, name, column, row[column], value)
                else:
                    assert row[column] == text, (cpath, name, column, row[column], text)
            loads = o.get("loads", {})
            for column in ("max_thrust_N", "max_acceleration_g", "max_dynamic_pressure_Pa", "max_mach"):
                same(column, loads.get(column))
            for column in ("flyable", "limits_active", "broken_limits", "status", "apogee_m"):
                same(column, o.get(column))
            checked += 1
    assert not rows, (cpath, "rows without a JSON object", list(rows))
assert checked >= 20, checked
print(f"ok: {checked} strategy rows agree between CSV and JSON")
PY

# meta.assumptions states only the models the case uses.
for spec in configs/us1976.json tests/regression/exponential/spec.json \
            tests/regression/cd_mach_nozzle/spec.json; do
  "$APOGEE" optimize "$spec" --strategy constant-q --set vehicle.mass_ratio=4 --quiet \
    -o "$WORK/assume.json" 2>/dev/null || { fail "optimize $spec"; continue; }
  python3 - "$WORK/assume.json" "$spec" <<'PY' || fail "$spec: meta.assumptions"
import json, sys
meta = json.load(open(sys.argv[1]))["meta"]
text = " ".join(meta["assumptions"])
spec = json.load(open(sys.argv[2]))
atmosphere = spec.get("atmosphere", {}).get("model", "constant")
assert ("exponential atmosphere" in text) == (atmosphere == "exponential"), text
assert ("U.S. Standard Atmosphere 1976:" in text) == (atmosphere == "us1976"), text
assert ("nozzle of design exit pressure" in text) == ("exit_pressure_atm" in spec.get("engine", {})), text
assert ("Cd(Mach): linear" in text) == isinstance(spec["vehicle"]["drag_coefficient"], dict), text
PY
done

# --format table: the essentials, one row per case and strategy, a failed strategy in its place.
table() { # table NAME EXPECTED_EXIT WANTED_TEXT... -- ARGS...
  local name=$1 code=$2
  shift 2
  local want=()
  while [ "$1" != "--" ]; do want+=("$1"); shift; done
  shift
  "$APOGEE" "$@" --format table >"$WORK/$name.txt" 2>"$WORK/$name.err"
  local rc=$?
  [ $rc -eq "$code" ] || fail "$name: exit $rc, expected $code: $(head -c 300 "$WORK/$name.err")"
  for w in "${want[@]}"; do
    grep -qF -- "$w" "$WORK/$name.txt" || fail "$name: no \"$w\" in: $(head -c 600 "$WORK/$name.txt")"
  done
}
nodrag=(--set vehicle.mass_ratio=4 --set vehicle.drag_coefficient=0)
table optimize 4 "strategy" "apogee m" "max q kPa" "limit binds" "constant q" \
  "failed: constant q is undefined without drag" "constant mass flow" "optimal program" -- \
  optimize "${nodrag[@]}"
table optimize-sweep 0 "vehicle.mass_ratio" "35447" "49830" -- optimize --set vehicle.mass_ratio=4,6
table simulate 0 "event" "burnout" "max-q" "apogee" "  3544" -- simulate --set vehicle.mass_ratio=4
table simulate-failed 4 "failed: constant q is undefined without drag" -- simulate "${nodrag[@]}"
table curve 0 "phi %" "apogee m" -- curve --set vehicle.mass_ratio=4 --phi -10:10:10
table dispersion 4 "nominal apogee m" "p50 m" "constant mass flow" \
  "failed: fails on the nominal case: constant q is undefined without drag" -- \
  dispersion "${nodrag[@]}" --strategy constant-q,constant-mdot \
  --vary vehicle.dry_mass_kg=uniform:190:210 --samples 20
table size 4 "vehicle.mass_ratio for a 300000 m apogee" "the smallest value that reaches" \
  "failed: at vehicle.mass_ratio = 4 constant q fails" -- size "${nodrag[@]}" \
  --target-apogee-m 300000
# Every row of a table has as many columns as its heading (the widths hold).
python3 - "$WORK/optimize.txt" <<'PY' || fail "optimize table: ragged"
import sys
lines = open(sys.argv[1]).read().splitlines()
assert len(lines) == 4, lines  # the heading and three strategies
note = lines[0].index("note")
assert all(len(l) >= note for l in lines[1:]), lines
PY

# On a terminal the table is the default; in a pipe JSON (optimize, dispersion, size) or CSV
# (simulate, curve) stay the default, so scripts see no change.
on_tty() { python3 -c 'import os, pty, sys; pty.spawn(sys.argv[1:])' "$@"; }
on_tty "$APOGEE" optimize --set vehicle.mass_ratio=4 >"$WORK/tty.txt" 2>&1
grep -q "apogee m" "$WORK/tty.txt" && ! grep -q '"meta"' "$WORK/tty.txt" ||
  fail "optimize on a terminal: no table: $(head -c 300 "$WORK/tty.txt")"
on_tty "$APOGEE" simulate --set vehicle.mass_ratio=4 >"$WORK/tty_sim.txt" 2>&1
grep -q "burnout" "$WORK/tty_sim.txt" || fail "simulate on a terminal: no table"
"$APOGEE" optimize --set vehicle.mass_ratio=4 | head -c 1 | grep -q '{' ||
  fail "optimize in a pipe: not JSON"
"$APOGEE" simulate --set vehicle.mass_ratio=4 | head -1 | grep -q '^case,strategy,t_s' ||
  fail "simulate in a pipe: not CSV"
# -o FILE writes the machine format even from a terminal.
on_tty "$APOGEE" optimize --set vehicle.mass_ratio=4 -o "$WORK/tty_file.json" >/dev/null 2>&1
head -c 1 "$WORK/tty_file.json" | grep -q '{' || fail "optimize -o from a terminal: not JSON"

[ "$failures" -eq 0 ] || { echo "$failures check(s) failed"; exit 1; }
echo "PASS: outputs: CSV = JSON, tables"
