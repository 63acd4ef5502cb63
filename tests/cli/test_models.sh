#!/usr/bin/env bash
# The models beyond the paper's (docs/reference/models.md) through the CLI: optimize, curve
# and simulate run on configs/us1976.json and an exponential atmosphere in every format, say
# "not applicable" for the paper's solvers, and a flight beyond the standard's 1000 km top flies
# on in vacuum.
#
#   bash test_models.sh /path/to/apogee /path/to/source_root
set -u

apogee=${1:?usage: test_models.sh APOGEE SOURCE_ROOT}
root=${2:?usage: test_models.sh APOGEE SOURCE_ROOT}
[[ -x "$apogee" ]] || { echo "SKIP: $apogee is not an executable"; exit 77; }
spec="$root/configs/us1976.json"
work=$(mktemp -d "${TMPDIR:-/tmp}/apogee-models.XXXXXX")
trap 'rm -rf "$work"' EXIT

failed=0
# run NAME WANT_RC FRAGMENT_ON_STDOUT_OR_STDERR ARGS...
run() {
  local name=$1 want=$2 fragment=$3
  shift 3
  timeout 120 "$apogee" "$@" >"$work/out" 2>"$work/err" </dev/null
  local rc=$?
  if [[ $rc -ne $want ]] || ! grep -qF -- "$fragment" "$work/out" "$work/err"; then
    echo "FAIL: $name: exit $rc (want $want), fragment \"$fragment\""
    head -c 400 "$work/err"
    failed=$((failed + 1))
  else
    echo "ok: $name"
  fi
}

run optimize-json 0 '"stationarity_root": {' optimize "$spec" --set vehicle.mass_ratio=4
run optimize-json-na 0 '"applicable": false' optimize "$spec" --set vehicle.mass_ratio=4
run optimize-jsonl 0 '"models":' optimize "$spec" --format jsonl
run optimize-csv 0 'constant_mdot,ok,,' optimize "$spec" --format csv
run optimize-csv-na 0 'not applicable' optimize "$spec" --format csv --set vehicle.mass_ratio=6
run optimize-exponential 0 'exponential air' optimize --set atmosphere.model=exponential \
  --set vehicle.mass_ratio=4
run curve-q 0 'constant_q,0,' curve "$spec" --phi -10:10:10 --set vehicle.mass_ratio=4
run curve-mdot 0 'constant_mdot,0,' curve "$spec" --strategy constant-mdot --phi -10:10:10 \
  --set vehicle.mass_ratio=4
run simulate-summary 0 'adaptive' simulate "$spec" --summary --set vehicle.mass_ratio=4
run simulate-series 0 'v_m_s,h_m,a_m_s2,mach,dynamic_pressure_Pa,drag_N,phase' simulate "$spec" --strategy constant-mdot --mass-flow 12 \
  --set vehicle.mass_ratio=4
run simulate-json 0 '"dynamic_pressure_Pa"' simulate "$spec" --format json --q 1200 \
  --set vehicle.mass_ratio=4
run above-1000-km 0 '"status": "ok"' optimize --fail-fast "$spec" --set vehicle.mass_ratio=40 \
  --set vehicle.drag_coefficient=0.01
grep -q '"apogee_m": [1-9][0-9]\{6\}' "$work/out" && echo "ok: above-1000-km apogee" ||
  { echo "FAIL: above-1000-km: no apogee above 1000 km"; failed=$((failed + 1)); }
run bad-model 2 'did you mean "us1976"?' optimize "$spec" --set atmosphere.model=us1977

# Output identical for any thread count, as for the paper's model.
"$apogee" optimize "$spec" --format csv --threads 1 >"$work/t1" 2>/dev/null
"$apogee" optimize "$spec" --format csv --threads 3 >"$work/t3" 2>/dev/null
if cmp -s "$work/t1" "$work/t3"; then echo "ok: threads"; else echo "FAIL: threads"; failed=$((failed + 1)); fi

[[ $failed -eq 0 ]] && echo "PASS" || { echo "$failed failure(s)"; exit 1; }
