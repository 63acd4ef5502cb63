#!/usr/bin/env bash
# Messages users read (docs/reference/errors.md): short however long the input, unusual values noted
# with what they may mean, a range that would overflow kept in range, text keys settable.
#   bash test_messages.sh /path/to/apogee /path/to/source_root
set -u
apogee=${1:?usage: test_messages.sh APOGEE SOURCE_ROOT}
root=${2:?usage: test_messages.sh APOGEE SOURCE_ROOT}
[[ -x "$apogee" ]] || { echo "SKIP: $apogee is not an executable"; exit 77; }
work=$(mktemp -d "${TMPDIR:-/tmp}/apogee-messages.XXXXXX")
trap 'rm -rf "$work"' EXIT
passed=0 failed=0
check() { # check NAME COMMAND...: the command must succeed
  local name=$1
  shift
  if "$@"; then passed=$((passed + 1)); echo "ok   $name"; else failed=$((failed + 1)); echo "FAIL $name"; fi
}
# run EXPECTED_RC ARGS...: apogee ARGS with stdout in $work/out, stderr in $work/err.
run() {
  local expected=$1
  shift
  "$apogee" "$@" >"$work/out" 2>"$work/err" </dev/null
  local rc=$?
  [[ $rc -eq $expected ]] || { echo "  exit $rc, expected $expected: $(head -c 300 "$work/err")"; return 1; }
}
short() { [[ $(wc -c <"$work/err") -lt 1200 ]] || { echo "  stderr $(wc -c <"$work/err") bytes"; return 1; }; }

# Echoes: a 1 MB key, a 100 KB --set value and key, a 60000-deep bracket, CLI11's own messages.
python3 -c "import json; print(json.dumps({'vehicle': {'x' * 1000000: 1}}))" >"$work/key.json"
check "a 1 MB key: exit 2" run 2 optimize "$work/key.json"
check "a 1 MB key: the message is short" short
check "a 1 MB key: cut with ..." grep -q 'xxx\.\.\.' "$work/err"
long=$(printf '4%.0s' {1..100000})
check "a 100 KB --set value: exit 2" run 2 optimize --set "vehicle.mass_ratio=x$long"
check "a 100 KB --set value: the message is short" short
check "a 100 KB --set key: exit 2" run 2 optimize --set "v$long=3"
check "a 100 KB --set key: the message is short" short
deep=$(printf '[%.0s' {1..60000})
check "a 60000-deep bracket in --set: exit 2" run 2 optimize --set "vehicle.mass_ratio=$deep"
check "a 60000-deep bracket in --set: the message is short" short
check "a 100 KB subcommand name: short" bash -c '"$0" "$1" >/dev/null 2>"$2"; [[ $(wc -c <"$2") -lt 1200 ]]' \
  "$apogee" "x$long" "$work/err"
check "--q 0: exit 2" run 2 simulate --q 0
check "--q 0: says what the rule is" grep -q '"0" is not a finite number > 0' "$work/err"
check "--q 0: no 300-digit DBL_MAX" bash -c '! grep -q 1797693134862315 "$0"' "$work/err"
check "--target-apogee-m -1: the rule" run 2 size --target-apogee-m -1
check "--target-apogee-m -1: the rule" grep -q '"-1" is not a finite number > 0' "$work/err"

# Unusual values: a note that names the value and what it may mean; the run goes on.
check "a 98 m diameter runs" run 0 optimize --set vehicle.diameter_m=98 --strategy constant-q -o "$work/d.json"
check "a 98 m diameter: the note on stderr" grep -q 'note: vehicle.diameter_m is 98 m.*give 0.098' "$work/err"
check "a 98 m diameter: the note in meta.notes" grep -q 'vehicle.diameter_m is 98 m' "$work/d.json"
check "12000 kg at 98 mm: exit 0 or 4" bash -c '"$0" optimize "$1" --set vehicle.diameter_m=0.098 \
  --set vehicle.dry_mass_kg=12000 --format csv >/dev/null 2>"$2"; [[ $? -eq 0 || $? -eq 4 ]]' \
  "$apogee" "$root/configs/motor_m1670.json" "$work/err"
check "12000 kg at 98 mm: the note" grep -q 'vehicle.dry_mass_kg 12000 kg is heavier than a solid steel cylinder' "$work/err"
check "the paper's case has no note" run 0 optimize --strategy constant-q
check "the paper's case has no note (stderr empty)" test ! -s "$work/err"

# A range whose last value would round past the largest double: kept at TO, every case valid.
check "a range up to the largest double" run 0 optimize --set vehicle.mass_ratio=4 \
  --set 'vehicle.max_dynamic_pressure_Pa=1e308:1.7976931348623157e308:7.97693134942085e+307' \
  --strategy constant-q --format csv
check "... its last value is TO" grep -q '^1,1.7976931348623157e+308,' "$work/out"

# Text keys are set like leaves: --set description=TEXT, the text as it is.
check "--set description" run 0 optimize --set 'description=a 98 mm rocket, 4,6 null' --strategy constant-q -o "$work/t.json"
check "--set description: in meta.resolved_spec" grep -q "\"description\": \"a 98 mm rocket, 4,6 null\"" "$work/t.json"
echo "$passed passed, $failed failed"
[[ $failed -eq 0 ]]
