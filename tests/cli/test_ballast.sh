#!/usr/bin/env bash
# Ballast to a target apogee (docs/reference/motors.md, docs/theory/dispersion.md section 5): `apogee size
# --strategy thrust-curve` on the motor spec configs/motor_m1670.json. The sized dry mass, fed
# back into `apogee optimize --set vehicle.dry_mass_kg=VALUE`, flies the motor to the target
# within the stated tolerance (apogee_tolerance_m, 1e-6 of it), and 0.1 % either side of it
# brackets the target (the largest dry mass that reaches it: the apogee falls with the mass);
# a target between the apogee at the spec's dry mass and the apogee's peak at a lighter rocket
# is found past the peak; one above the peak is that strategy's failure (exit 4, the peak
# named); the diameter and the drag coefficient size the same way.
#   bash test_ballast.sh /path/to/apogee /path/to/source_root
set -u
APOGEE=$(realpath "${1:?usage: test_ballast.sh APOGEE SOURCE_ROOT}")
ROOT=$(realpath "${2:?usage: test_ballast.sh APOGEE SOURCE_ROOT}")
[ -x "$APOGEE" ] || { echo "SKIP: $APOGEE is not executable"; exit 77; }
command -v python3 >/dev/null || { echo "SKIP: python3 is needed to read the JSON"; exit 77; }
WORK=$(mktemp -d "${TMPDIR:-/tmp}/apogee-ballast.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
cd "$ROOT" || exit 1
SPEC=configs/motor_m1670.json
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
ok() { echo "ok   $*"; }

# The motor's apogee with LEAF at VALUE (optimize --set, the thrust-curve strategy).
apogee_at() { # LEAF VALUE
  "$APOGEE" optimize "$SPEC" --quiet --strategy thrust-curve --set "$1=$2" -o "$WORK/at.json" &&
    python3 -c "import json, sys; print(repr(json.load(open(sys.argv[1]))['cases'][0]['thrust_curve']['apogee_m']))" \
      "$WORK/at.json"
}

# sized LEAF TARGET [SIZE_ARGS...]: size LEAF for TARGET, then fly the value and its 0.1 %
# neighbours; the value must fly to the target within the tolerance and the neighbours
# bracket it the way apogee_grows_with_value says.
sized() {
  local leaf=$1 target=$2
  shift 2
  if ! "$APOGEE" size "$SPEC" --strategy thrust-curve --solve-for "$leaf" --target-apogee-m "$target" \
    "$@" -o "$WORK/size.json" 2>"$WORK/err"; then
    fail "size $leaf for $target m: $(cat "$WORK/err")"
    return
  fi
  read -r value tol grows < <(python3 -c "
import json, sys
[s] = json.load(open(sys.argv[1]))['strategies']
assert s['strategy'] == 'thrust_curve' and s['status'] == 'ok', s
print(repr(s['value']), repr(s['apogee_tolerance_m']), s['apogee_grows_with_value'])" "$WORK/size.json")
  local h lo hi
  h=$(apogee_at "$leaf" "$value") && lo=$(apogee_at "$leaf" "$(python3 -c "print(repr($value * 0.999))")") &&
    hi=$(apogee_at "$leaf" "$(python3 -c "print(repr($value * 1.001))")") || {
    fail "optimize at the sized $leaf"
    return
  }
  if python3 -c "
import sys
target, tol, h, lo, hi, grows = $target, $tol, $h, $lo, $hi, '$grows' == 'True'
assert abs(tol - 1e-6 * target) < 1e-12 * target, tol
assert abs(h - target) <= tol, (h, target, tol)
# 0.1 % less and more of the leaf: the apogee on either side of the target.
assert (lo < target < hi) if grows else (lo > target > hi), (lo, target, hi, grows)
print(f'$leaf = {$value!r}: apogee {h!r} m (target $target m, |error| {abs(h - target):.3g} m <= {tol} m); '
      f'at -0.1 %: {lo:.2f} m, +0.1 %: {hi:.2f} m')"; then
    ok "$leaf sized for $target m flies there"
  else
    fail "$leaf sized for $target m"
  fi
}

# The ballast: 5 kg without the motor flies to 5619.6 m; the dry mass for 5000 m (the default
# leaf on a motor spec, given explicitly here too).
sized vehicle.dry_mass_kg 5000
"$APOGEE" size "$SPEC" --strategy thrust-curve --target-apogee-m 5000 -o "$WORK/default.json" ||
  fail "size with the default leaf"
python3 -c "
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
assert a['solve_for'] == 'vehicle.dry_mass_kg' and a['strategies'] == b['strategies']" \
  "$WORK/default.json" "$WORK/size.json" || fail "the default leaf of a motor spec is the dry mass"
# Above the apogee at 5 kg, below its peak (about 5660 m near 4.1 kg: a lighter rocket loses
# more to drag): found past the peak, the largest dry mass that reaches it.
sized vehicle.dry_mass_kg 5640
python3 -c "
import json, sys
[s] = json.load(open(sys.argv[1]))['strategies']
assert 4.1 < s['value'] < 5, s['value']" "$WORK/size.json" || fail "5640 m: the value past the peak"
# Other leaves: a wider and a draggier rocket.
sized vehicle.diameter_m 5000
sized vehicle.drag_coefficient 5000

# Out of reach: a target above the peak is that strategy's failure, exit 4, naming the peak.
"$APOGEE" size "$SPEC" --strategy thrust-curve --target-apogee-m 20000 -o "$WORK/far.json" \
  2>"$WORK/err"
rc=$?
if [ $rc -ne 4 ]; then
  fail "an unreachable target: exit $rc, expected 4 ($(cat "$WORK/err"))"
elif ! grep -qF "thrust-curve has no value: the target apogee 20000 m is out of reach with vehicle.dry_mass_kg" "$WORK/err" ||
  ! grep -qF "motor apogee peaks at 5659" "$WORK/err"; then
  fail "an unreachable target: the message: $(cat "$WORK/err")"
elif ! python3 -c "
import json, sys
[s] = json.load(open(sys.argv[1]))['strategies']
assert s['status'] == 'failed' and 'value' not in s and 'peaks at' in s['error'], s" "$WORK/far.json"; then
  fail "an unreachable target: the output"
else
  # The peak named is one: 2 % of the dry mass either side flies lower.
  read -r peak at < <(python3 -c "
import json, re, sys
[s] = json.load(open(sys.argv[1]))['strategies']
m = re.search(r'peaks at ([0-9.e+]+) m at ([0-9.e+]+)', s['error'])
print(m.group(1), m.group(2))" "$WORK/far.json")
  below=$(apogee_at vehicle.dry_mass_kg "$(python3 -c "print($at * 0.98)")")
  above=$(apogee_at vehicle.dry_mass_kg "$(python3 -c "print($at * 1.02)")")
  if python3 -c "assert $below < $peak and $above < $peak, ($below, $peak, $above)"; then
    ok "an unreachable target fails the strategy (exit 4) and names the peak ($peak m at $at kg; $below and $above m at -/+2 %)"
  else
    fail "the peak named: $peak m at $at kg, but $below and $above m at -/+2 %"
  fi
fi

[ $failures -eq 0 ] || { echo "$failures check(s) failed"; exit 1; }
echo "PASS: ballast"
