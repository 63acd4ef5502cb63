#!/usr/bin/env bash
# apogee compare as CI uses it (docs/reference/compare.md): the page's claims, measured.
#  1. Every config in configs/: two runs at solver.xtol_rel 1e-9 and 1e-3 match at --rtol 1e-6
#     in the paper's model; in the other models the apogees match at 1e-6 and the decisions and
#     what follows from them move by at most the documented bound (2e-2; 1e-1 the time of a peak
#     at a kink of the load, a sample's time).
#  2. The CI recipe, on a sweep of each model (paper, U.S. 1976, exponential, motor): it passes
#     on noise (the search stopped at xtol_rel 1e-3; the integrator's tolerance moved by 1e-6 of
#     itself, which reshuffles its steps as another build's round-off does) and catches a 0.1 %
#     change of the dry mass, in every case, by its apogees.
# Usage: bash test_compare_ci.sh /path/to/apogee /path/to/source_root
# Exit 0: pass; non-zero: fail; 77: skipped.
set -u

APOGEE=${1:?usage: test_compare_ci.sh APOGEE SOURCE_ROOT}
ROOT=${2:?usage: test_compare_ci.sh APOGEE SOURCE_ROOT}
[ -x "$APOGEE" ] || { echo "SKIP: $APOGEE is not executable"; exit 77; }
command -v awk >/dev/null || { echo "SKIP: awk not found"; exit 77; }

WORK=$(mktemp -d "${TMPDIR:-/tmp}/apogee-compare-ci.XXXXXX") || exit 1
trap 'rm -rf "$WORK"' EXIT
cd "$ROOT" || exit 1

# The CI recipe of docs/reference/compare.md, word for word after the two files.
RECIPE=(--rtol 1e-2 --tol apogee_m=1e-6 --tol loads=1e-1)

failures=0
fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}

optimize() {  # optimize OUT SPEC ARGS...: JSON of `apogee optimize SPEC ARGS` in OUT
  local out=$1
  shift
  "$APOGEE" optimize "$@" --quiet --format json -o "$out" 2>"$WORK/optimize_err.txt" ||
    fail "apogee optimize $*: $(head -c 300 "$WORK/optimize_err.txt")"
}

run_compare() {  # sets rc; stdout in out.txt, stderr in err.txt
  "$APOGEE" compare "$@" >"$WORK/out.txt" 2>"$WORK/err.txt"
  rc=$?
}

# The largest "rel" of the difference lines (0 when none; a string's is its largest number's).
largest_rel() {
  awk '{ r = $NF; if (r == "inf") r = 1e308; if (r != "-" && r + 0 > m) m = r + 0 } END { printf "%.1e\n", m + 0 }' \
    "$WORK/out.txt"
}

# 1. xtol_rel 1e-9 against 1e-3 on every config.
for spec in configs/*.json; do
  name=$(basename "$spec" .json)
  optimize "$WORK/$name.9.json" "$spec"
  optimize "$WORK/$name.3.json" "$spec" --set solver.xtol_rel=1e-3
  run_compare "$WORK/$name.9.json" "$WORK/$name.3.json" --rtol 1e-6
  echo "xtol_rel 1e-9 vs 1e-3, --rtol 1e-6: $name: exit $rc, $(wc -l <"$WORK/out.txt") difference(s), largest rel $(largest_rel)"
  case $name in
    paper | paper_tolerances)  # the paper's model: everything matches
      [ "$rc" -eq 0 ] || fail "$name: xtol_rel 1e-9 vs 1e-3 must match at --rtol 1e-6: $(head -3 "$WORK/out.txt")"
      ;;
    *)
      [ "$rc" -le 1 ] || fail "$name: compare failed: $(cat "$WORK/err.txt")"
      if grep -q '\.apogee_m  ' "$WORK/out.txt"; then
        fail "$name: an apogee differs at --rtol 1e-6: $(grep '\.apogee_m  ' "$WORK/out.txt" | head -3)"
      fi
      # A peak's time at a kink of the load (the atmosphere's layers and rows, a Cd(Mach) kink)
      # is a sample's: it moves by an accepted step of the integrator (seconds in the upper air;
      # measured 6e-2 on mass ratios 2 to 10), bounded as the recipe bounds the loads, 1e-1;
      # every other field by 2e-2.
      awk -v bound=2e-2 -v kink_bound=1e-1 '{ b = $3 ~ /\.loads\.[a-z_]*_time_s$/ ? kink_bound : bound }
          $NF == "-" || $NF == "inf" || $NF + 0 > b { print; bad = 1 } END { exit bad }' \
        "$WORK/out.txt" >"$WORK/beyond.txt" ||
        fail "$name: differences beyond the documented bounds (2e-2, 1e-1 a peak's time): $(head -3 "$WORK/beyond.txt")"
      ;;
  esac
  run_compare "$WORK/$name.9.json" "$WORK/$name.3.json" "${RECIPE[@]}"
  [ "$rc" -eq 0 ] || fail "$name: the CI recipe must pass xtol_rel 1e-3: $(head -3 "$WORK/out.txt")"
done

# 2. The recipe on a sweep of each model: noise passes, a 0.1 % heavier rocket is caught in each
# case by its apogees (every strategy's).
check_model() {  # check_model NAME SPEC DRY_MASS_SWEEP HEAVIER_SWEEP ARGS...
  local name=$1 spec=$2 dry=$3 heavier=$4
  shift 4
  local base=$WORK/$name.base.json
  optimize "$base" "$spec" --set "vehicle.dry_mass_kg=$dry" "$@"
  optimize "$WORK/$name.xtol.json" "$spec" --set "vehicle.dry_mass_kg=$dry" "$@" --set solver.xtol_rel=1e-3
  optimize "$WORK/$name.heavier.json" "$spec" --set "vehicle.dry_mass_kg=$heavier" "$@"
  local noise=("$WORK/$name.xtol.json")
  if [ "$name" != paper ]; then  # the adaptive integrator's steps reshuffled
    optimize "$WORK/$name.steps.json" "$spec" --set "vehicle.dry_mass_kg=$dry" "$@" \
      --set solver.rtol=1.000001e-10
    noise+=("$WORK/$name.steps.json")
  fi
  for actual in "${noise[@]}"; do
    run_compare "$base" "$actual" "${RECIPE[@]}"
    [ "$rc" -eq 0 ] || fail "$name: the recipe must pass $(basename "$actual"): $(head -3 "$WORK/out.txt")"
  done
  local cases strategies
  cases=$(python3 -c 'import json,sys; print(len(json.load(open(sys.argv[1]))["cases"]))' "$base")
  strategies=$(python3 -c 'import json,sys; c=json.load(open(sys.argv[1]))["cases"][0]; print(sum(1 for v in c.values() if isinstance(v, dict) and "apogee_m" in v))' "$base")
  for options in "--rtol 1e-6" "${RECIPE[*]}"; do
    # shellcheck disable=SC2086
    run_compare "$base" "$WORK/$name.heavier.json" $options
    local caught
    caught=$(grep -Ec '^case [0-9]+  [a-z_]+\.apogee_m  ' "$WORK/out.txt")
    [ "$rc" -eq 1 ] && [ "$caught" -eq $((cases * strategies)) ] ||
      fail "$name: 0.1 % dry mass at $options: exit $rc, $caught of $((cases * strategies)) apogees differ"
  done
  echo "recipe: $name: $cases case(s) x $strategies strateg(ies): noise passes, 0.1 % dry mass caught"
}

check_model paper configs/paper.json 200 200.2 --set vehicle.mass_ratio=4,8
check_model us1976 configs/us1976.json 200 200.2 --set vehicle.mass_ratio=4,8
check_model exponential tests/regression/exponential/spec.json 200 200.2
check_model motor configs/motor_m1670.json 4,6 4.004,6.006

if [ "$failures" -ne 0 ]; then
  echo "$failures check(s) failed"
  exit 1
fi
echo "PASS"
