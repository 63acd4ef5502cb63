#!/usr/bin/env bash
# Drag curves from files (docs/reference/models.md): vehicle.drag_coefficient as the path
# of a CSV of Mach and Cd in its three forms (RocketPy's two columns, the same under a header,
# OpenRocket's named columns) flies every strategy to the same results, to the bit, as the
# inline table of the same rows (the JSON minus meta, and `apogee compare` at tolerance 0); a
# relative path is looked for in the spec's folder, given by --set in the current directory;
# bad files are refused naming FILE:LINE and the rule (exit 2, nothing on stdout).
#   bash test_drag_files.sh /path/to/apogee /path/to/source_root
set -u
APOGEE=$(realpath "${1:?usage: test_drag_files.sh APOGEE SOURCE_ROOT}")
ROOT=$(realpath "${2:?usage: test_drag_files.sh APOGEE SOURCE_ROOT}")
[ -x "$APOGEE" ] || { echo "SKIP: $APOGEE is not executable"; exit 77; }
command -v python3 >/dev/null || { echo "SKIP: python3 is needed to read the JSON"; exit 77; }
WORK=$(mktemp -d "${TMPDIR:-/tmp}/apogee-drag.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
ok() { echo "ok   $*"; }
M1670="$ROOT/tests/data/motors/Cesaroni_M1670.eng"

# spec FILE DRAG: configs/motor_m1670.json's rocket with that drag coefficient.
spec() {
  cat >"$1" <<JSON
{ "vehicle": { "dry_mass_kg": 5, "diameter_m": 0.102, "drag_coefficient": $2 },
  "engine": { "thrust_curve": "$M1670" },
  "atmosphere": { "model": "us1976", "launch_altitude_m": 1400 },
  "gravity": { "model": "inverse_square" } }
JSON
}

# The same rows in the inline table and in the files.
mkdir -p "$WORK/rocket/aero" "$WORK/elsewhere"
spec "$WORK/inline.json" \
  '{ "mach": [0, 0.5, 0.9, 1.1, 1.3, 2.5], "cd": [0.45, 0.44, 0.52, 0.71, 0.62, 0.41] }'
printf '0,0.45\n0.5,0.44\n0.9,0.52\n1.1,0.71\n1.3,0.62\n2.5,0.41\n' >"$WORK/rocket/aero/rocketpy.csv"
printf '# a header row\nmach,cd\n0,0.45\n0.5,0.44\n0.9,0.52\n1.1,0.71\n1.3,0.62\n2.5,0.41\n' \
  >"$WORK/rocket/aero/headed.csv"
{
  printf '# Simulation 1\r\n'
  printf '# Time (s),Altitude (m),Mach number (\xe2\x80\x8b),Drag coefficient (\xe2\x80\x8b)\r\n'
  printf '# Event LAUNCH occurred at t=0 seconds\r\n'
  printf '0,0,0,0.45\r\n0.2,3,0.5,0.44\r\n0.4,12,0.9,0.52\r\n'
  printf '# Event BURNOUT occurred at t=0.5 seconds\r\n'
  printf '0.6,30,1.1,0.71\r\n0.8,55,1.3,0.62\r\n1.5,200,2.5,0.41\r\n'
} >"$WORK/rocket/aero/openrocket.csv"

"$APOGEE" optimize "$WORK/inline.json" --quiet -o "$WORK/inline_out.json" ||
  fail "optimize with the inline table"
for form in rocketpy headed openrocket; do
  spec "$WORK/rocket/$form.json" "\"aero/$form.csv\""
  (cd "$WORK/elsewhere" && "$APOGEE" optimize "../rocket/$form.json" --quiet \
    -o "$WORK/${form}_out.json" 2>"$WORK/err") || fail "optimize with $form.csv: $(cat "$WORK/err")"
  "$APOGEE" compare "$WORK/inline_out.json" "$WORK/${form}_out.json" --rtol 0 --atol 0 \
    --no-error-estimates --ignore meta.resolved_spec.vehicle.drag_coefficient >"$WORK/cmp" ||
    fail "compare at tolerance 0, $form: $(head -5 "$WORK/cmp")"
done
python3 - "$WORK" <<'PY' || fail "the file forms against the inline table"
import json, sys
w = sys.argv[1]
inline = json.load(open(f"{w}/inline_out.json"))
assert inline["meta"]["resolved_spec"]["vehicle"]["drag_coefficient"]["cd"][3] == 0.71
case = inline["cases"][0]
for s in ("constant_q", "constant_mdot", "optimal", "thrust_curve"):
    assert case[s]["status"] == "ok", (s, case[s].get("error"))
for form in ("rocketpy", "headed", "openrocket"):
    d = json.load(open(f"{w}/{form}_out.json"))
    assert d["meta"]["resolved_spec"]["vehicle"]["drag_coefficient"] == f"aero/{form}.csv"
    # Everything but meta, to the bit (Python's float repr is the shortest round trip).
    assert json.dumps(d["cases"]) == json.dumps(inline["cases"]), form
    assert d["meta"]["models"] == inline["meta"]["models"], form
print("ok: three file forms, every strategy, the inline table's output to the bit")
PY
[ $failures -eq 0 ] && ok "the three forms fly the inline table's results"

# --set: relative to the current directory.
(cd "$WORK/rocket" && "$APOGEE" optimize "$WORK/inline.json" --quiet --strategy thrust-curve \
  --set vehicle.drag_coefficient=aero/headed.csv -o "$WORK/set_out.json" 2>"$WORK/err") ||
  fail "--set vehicle.drag_coefficient=aero/headed.csv: $(cat "$WORK/err")"
"$APOGEE" optimize "$WORK/inline.json" --quiet --strategy thrust-curve -o "$WORK/inline_tc.json"
python3 - "$WORK" <<'PY' || fail "--set a Cd file"
import json, sys
w = sys.argv[1]
a, b = (json.load(open(f"{w}/{n}.json")) for n in ("inline_tc", "set_out"))
assert json.dumps(a["cases"]) == json.dumps(b["cases"])
assert b["meta"]["resolved_spec"]["vehicle"]["drag_coefficient"] == "aero/headed.csv"
PY
[ $failures -eq 0 ] && ok "--set a Cd file, relative to the current directory"

# refused NAME FRAGMENT ARGS...: exit 2, nothing on stdout, FRAGMENT on stderr.
source "$ROOT/tests/cli/lib_refused.sh"

# Bad files: name, content, the message's FILE:LINE: rule.
bad() {
  printf "$2" >"$WORK/rocket/$1.csv"
  spec "$WORK/rocket/$1.json" "\"$1.csv\""
  refused "bad Cd file: $1" "$WORK/rocket/$1.csv:$3" optimize "$WORK/rocket/$1.json" \
    --strategy thrust-curve
}
bad non_monotonic '0,0.4\n1,0.5\n0.8,0.6\n' '3: Mach numbers must be strictly increasing (Mach 0.8, Cd 0.6)'
bad negative_cd 'mach,cd\n0,0.4\n1,-0.5\n' '3: drag coefficients must be finite and >= 0 (Mach 1, Cd -0.5)'
bad missing_column '# Time (s),Mach number (-),Thrust (N)\n0,0,1\n1,1,2\n' \
  '1: the header names no drag coefficient column'
bad text_cell 'mach,cd\n0,0.4\n1,high\n' '3: Cd "high" is not a finite number'
bad empty '' '1: no rows: the file holds only comments or blank lines'
bad one_row 'mach,cd\n0,0.4\n' '1: a Cd table needs at least 2 rows'
refused "no such Cd file" "/vehicle/drag_coefficient: value \"nope.csv\": the Cd(Mach) file" \
  optimize "$WORK/inline.json" --set vehicle.drag_coefficient=nope.csv
spec "$WORK/s.json" '""'
refused "an empty path" "a non-empty string" optimize "$WORK/s.json"
# A Cd table needs the speed of sound (constant air without a pressure), file or inline.
cat >"$WORK/no_pressure.json" <<JSON
{ "vehicle": { "dry_mass_kg": 5, "diameter_m": 0.102, "drag_coefficient": "rocket/aero/headed.csv" },
  "engine": { "thrust_curve": "$M1670" }, "atmosphere": { "density_kg_m3": 1.2 } }
JSON
refused "a Cd file needs the speed of sound" "needs the speed of sound" optimize "$WORK/no_pressure.json"

[ $failures -eq 0 ] || { echo "$failures check(s) failed"; exit 1; }
echo "PASS: drag files"
