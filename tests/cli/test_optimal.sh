#!/usr/bin/env bash
# The optimal program (Goddard problem, docs/theory/goddard.md) through the CLI: `apogee optimize`
# reports an `optimal` object and each simple strategy's apogee as a fraction of it (< 1), a
# third CSV row "optimal"; `apogee simulate --strategy optimal` prints the program.
# Usage: bash test_optimal.sh /path/to/apogee /path/to/source_root
# Exit 0: pass; non-zero: fail; 77: skipped.
set -u

APOGEE=${1:?usage: test_optimal.sh APOGEE SOURCE_ROOT}
ROOT=${2:?usage: test_optimal.sh APOGEE SOURCE_ROOT}
[ -x "$APOGEE" ] || { echo "SKIP: $APOGEE is not executable"; exit 77; }
command -v python3 >/dev/null || { echo "SKIP: python3 is needed to read the JSON"; exit 77; }

WORK=$(mktemp -d "${TMPDIR:-/tmp}/apogee-optimal.XXXXXX") || exit 1
trap 'rm -rf "$WORK"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# optimize, JSON: the optimal object and the fractions.
"$APOGEE" optimize --format json -o "$WORK/opt.json" || fail "optimize --format json"
python3 - "$WORK/opt.json" <<'PY' || fail "optimize JSON: optimal fields"
import json, sys
doc = json.load(open(sys.argv[1]))
cases = doc["cases"]
assert len(cases) == 3, len(cases)
expected = {4: 40589.3, 6: 58559.8, 8: 73442.5}  # docs/theory/goddard.md
for c in cases:
    keys = list(c.keys())
    assert keys.index("optimal") > keys.index("constant_mdot") > keys.index("constant_q"), keys
    o = c["optimal"]
    for k in ("structure", "boost_end_velocity_m_s", "impulse_propellant_kg", "burnout_velocity_m_s",
              "burn_time_s", "burnout_altitude_m", "coast_altitude_m", "apogee_m", "apogee_time_s",
              "arc_thrust_start_N", "arc_thrust_end_N"):
        assert k in o, k
    assert o["structure"] == "impulse_arc_coast", o["structure"]
    assert o["max_thrust_N"] is None
    r = c["derived"]["mass_ratio"]
    assert abs(o["apogee_m"] - expected[round(r)]) < 0.1, (r, o["apogee_m"])
    for s in ("constant_q", "constant_mdot"):
        f = c[s]["apogee_fraction_of_optimal"]
        assert 0.5 < f < 1.0, (s, f)
        assert abs(f - c[s]["apogee_m"] / o["apogee_m"]) < 1e-12
    impulse = o["impulse_propellant_kg"] + o["arc_propellant_kg"]
    assert abs(impulse - c["derived"]["propellant_mass_kg"]) < 1e-9 * impulse
assert "optimal" in doc["meta"]["solver"]
PY

# optimize, CSV: the header (time_scale: the motor strategy's decision; motor, motor_file: its
# name and file), a third row per case.
"$APOGEE" optimize --format csv -o "$WORK/opt.csv" || fail "optimize --format csv"
header=$(head -1 "$WORK/opt.csv")
[ "$header" = "case,vehicle.mass_ratio,strategy,status,q_m_s,mass_flow_kg_s,time_scale,method,structure,motor,motor_file,liftoff_time_s,burnout_velocity_m_s,burn_time_s,burnout_altitude_m,coast_altitude_m,apogee_m,apogee_above_sea_level_m,apogee_time_s,apogee_error_estimate_m,apogee_extrapolated_m,apogee_gain_m,apogee_fraction_of_optimal,thrust_to_weight_at_launch,search_status,search_nlopt_code,search_evaluations,search_lower_bound,search_upper_bound,on_bound,max_thrust_N,max_acceleration_g,max_dynamic_pressure_Pa,max_mach,flyable,warning,limits_active,broken_limits,root_found,root_evaluations,root_burnout_velocity_m_s,root_mass_flow_kg_s,root_apogee_m,apogee_flown_at_root_m,error" ] \
  || fail "optimize CSV header changed: $header"
[ "$(grep -c ',optimal,' "$WORK/opt.csv")" = 3 ] || fail "optimize CSV: expected 3 optimal rows"
python3 -c 'import csv, sys; n = {len(r) for r in csv.reader(open(sys.argv[1]))}; assert len(n) == 1, n' \
  "$WORK/opt.csv" || fail "optimize CSV: ragged rows"

# A thrust bound: full thrust onto the arc, a lower apogee.
"$APOGEE" optimize --set engine.max_thrust_to_weight=5 --format json -o "$WORK/bounded.json" \
  || fail "optimize with engine.max_thrust_to_weight"
python3 - "$WORK/bounded.json" <<'PY' || fail "bounded optimal"
import json, sys
for c in json.load(open(sys.argv[1]))["cases"]:
    o = c["optimal"]
    assert o["structure"] == "full_thrust_arc_coast", o["structure"]
    assert abs(o["max_thrust_N"] - 5 * c["derived"]["launch_mass_kg"] * 9.80665) < 1e-6
    assert o["impulse_propellant_kg"] == 0
    assert o["arc_thrust_start_N"] <= o["max_thrust_N"]
    for s in ("constant_q", "constant_mdot"):
        assert c[s]["apogee_fraction_of_optimal"] < 1.0
PY
"$APOGEE" optimize --set engine.max_thrust_to_weight=1 >/dev/null 2>"$WORK/err"
[ $? -eq 2 ] || fail "engine.max_thrust_to_weight=1 must be a spec error (exit 2)"
grep -q "max_thrust_to_weight must be > 1" "$WORK/err" || fail "bound error message: $(cat "$WORK/err")"

# simulate --strategy optimal, CSV.
"$APOGEE" simulate --strategy optimal --set vehicle.mass_ratio=4 -o "$WORK/sim.csv" \
  || fail "simulate --strategy optimal"
[ "$(head -1 "$WORK/sim.csv")" = "case,strategy,t_s,mass_kg,mass_flow_kg_s,thrust_N,v_m_s,h_m,a_m_s2,mach,dynamic_pressure_Pa,drag_N,phase,impulse_propellant_kg,status,error" ] \
  || fail "simulate optimal header: $(head -1 "$WORK/sim.csv")"
python3 - "$WORK/sim.csv" <<'PY' || fail "simulate optimal CSV content"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
phases = [r["phase"] for r in rows]
assert phases[0] == "impulse" and "arc" in phases and phases[-1] == "coast", set(phases)
assert abs(float(rows[0]["impulse_propellant_kg"]) - 143.489) < 1e-3
t = [float(r["t_s"]) for r in rows]
assert all(b >= a for a, b in zip(t, t[1:])), "time not increasing"
assert abs(float(rows[-1]["h_m"]) - 40589.33) < 0.01, rows[-1]["h_m"]
assert float(rows[-1]["v_m_s"]) == 0.0
assert abs(float(rows[-1]["mass_kg"]) - 200) < 1e-9
arc = [r for r in rows if r["phase"] == "arc"]
thrust = [float(r["thrust_N"]) for r in arc]
assert all(b <= a for a, b in zip(thrust, thrust[1:])), "arc thrust must fall"
assert len([r for r in rows if r["phase"] == "coast"]) == 50
PY

# simulate --strategy optimal, JSON and summary.
"$APOGEE" simulate --strategy optimal --format json -o "$WORK/sim.json" || fail "simulate json"
python3 - "$WORK/sim.json" <<'PY' || fail "simulate optimal JSON"
import json, sys
doc = json.load(open(sys.argv[1]))
for c in doc["cases"]:
    assert c["strategy"] == "optimal"
    s = c["series"]
    n = len(s["t_s"])
    for k in ("phase", "mass_kg", "mass_flow_kg_s", "thrust_N", "v_m_s", "h_m", "impulse_propellant_kg"):
        assert len(s[k]) == n, k
    assert abs(s["h_m"][-1] - c["optimal"]["apogee_m"]) < 1e-6 * c["optimal"]["apogee_m"]
    assert c["summary"]["semi_analytic"]["apogee_m"] == c["optimal"]["apogee_m"]
PY
"$APOGEE" simulate --strategy optimal --summary -o "$WORK/sum.csv" || fail "simulate --summary"
[ "$(grep -c ',optimal,semi_analytic,' "$WORK/sum.csv")" = 3 ] || fail "summary rows"
"$APOGEE" simulate --strategy optimal --q 300 >/dev/null 2>&1
[ $? -eq 2 ] || fail "--q with --strategy optimal must be a usage error"

# Other models: the direct method's program, flown to its apogee, is the optimize optimum.
"$APOGEE" simulate --strategy optimal "$ROOT/configs/us1976.json" --set vehicle.mass_ratio=4 \
  --format json -o "$WORK/us_sim.json" || fail "simulate --strategy optimal on us1976"
"$APOGEE" optimize "$ROOT/configs/us1976.json" --set vehicle.mass_ratio=4 --quiet \
  -o "$WORK/us_opt.json" || fail "optimize on us1976"
python3 - "$WORK/us_sim.json" "$WORK/us_opt.json" <<'PY' || fail "us1976: simulated optimal program"
import json, sys
sim = json.load(open(sys.argv[1]))["cases"][0]
opt = json.load(open(sys.argv[2]))["cases"][0]
s = sim["series"]
h_opt = opt["optimal"]["apogee_m"]
assert opt["optimal"]["method"] == "indirect", opt["optimal"]["method"]
assert opt["optimal"]["structure"] == "impulse_arc_coast", opt["optimal"]["structure"]
assert opt["optimal"]["conditions"]["satisfied"] is True
assert s["phase"][0] == "impulse" and s["phase"][1] == "arc" and s["phase"][-1] == "coast", \
    (s["phase"][0], s["phase"][-1])
assert all(b >= a for a, b in zip(s["t_s"], s["t_s"][1:])), "time must not decrease"
assert abs(s["h_m"][-1] - h_opt) < 1e-9 * h_opt, (s["h_m"][-1], h_opt)
assert abs(s["v_m_s"][-1]) == 0.0
assert sim["summary"]["indirect"]["apogee_m"] == h_opt
# the propellant is spent: the impulse, then the arc down to the dry mass
assert abs(s["impulse_propellant_kg"][0] - opt["optimal"]["impulse_propellant_kg"]) < 1e-9
arc = [i for i, p in enumerate(s["phase"]) if p == "arc"]
assert abs(s["mass_kg"][arc[-1]] - 200.0) < 1e-6, s["mass_kg"][arc[-1]]
PY

# --set solver.optimal_method: the direct method instead, or as a check of the indirect optimum.
"$APOGEE" optimize "$ROOT/configs/us1976.json" --set vehicle.mass_ratio=4 --quiet \
  --set solver.optimal_method=both -o "$WORK/us_both.json" || fail "optimal_method both"
"$APOGEE" optimize "$ROOT/configs/us1976.json" --set vehicle.mass_ratio=4 --quiet \
  --optimal-method direct -o "$WORK/us_direct.json" || fail "--optimal-method direct"
python3 - "$WORK/us_both.json" "$WORK/us_direct.json" <<'PY' || fail "optimal_method direct / both"
import json, sys
both = json.load(open(sys.argv[1]))
direct = json.load(open(sys.argv[2]))
o, d = both["cases"][0]["optimal"], direct["cases"][0]["optimal"]
assert both["meta"]["resolved_spec"]["solver"]["optimal_method"] == "both"
assert "checked by the Goddard problem, direct method" in both["meta"]["solver"]["optimal"]
assert o["method"] == "indirect" and d["method"] == "direct", (o["method"], d["method"])
check = o["direct_check"]
assert check["apogee_m"] == d["apogee_m"], (check, d["apogee_m"])
# The direct method (12 segments) is a lower bound, 1e-6 to 4e-6 below (docs/theory/goddard.md).
assert -abs(check["apogee_error_estimate_m"]) < check["gap_m"] < 5e-6 * o["apogee_m"], check
PY

# A structure the indirect solver does not build (a second boundary arc within 5 g and 50 kPa):
# the shooting on the switching times gives the result, simulate flies the same program.
LIMITS=(--set vehicle.mass_ratio=4 --set vehicle.max_acceleration_g=5
        --set vehicle.max_dynamic_pressure_Pa=50000 --strategy optimal)
"$APOGEE" optimize "$ROOT/configs/us1976.json" "${LIMITS[@]}" --quiet -o "$WORK/shot.json" \
  || fail "optimize: shooting"
"$APOGEE" optimize "$ROOT/configs/us1976.json" "${LIMITS[@]}" --quiet --format csv \
  -o "$WORK/shot.csv" || fail "optimize: shooting, CSV"
"$APOGEE" simulate "$ROOT/configs/us1976.json" "${LIMITS[@]}" --format json -o "$WORK/shot_sim.json" \
  || fail "simulate: shooting"
python3 - "$WORK/shot.json" "$WORK/shot.csv" "$WORK/shot_sim.json" <<'PY' || fail "shooting fields"
import csv, json, sys
def row_limits(path):
    return [r for r in csv.DictReader(open(path)) if r["strategy"] == "optimal"][0]["limits_active"]
o = json.load(open(sys.argv[1]))["cases"][0]["optimal"]
assert o["method"] == "shooting", o["method"]
assert "the necessary conditions do not hold" in o["indirect_failure"], o["indirect_failure"]
n = o["newton"]
assert n["converged"] and n["stationarity"] < 1e-6, n
assert n["switches"] and all({"phase", "duration_s", "apogee_gradient_m_s"} <= set(w)
                            for w in n["switches"]), n["switches"]
assert o["start"] in ("direct", "indirect"), o["start"]
assert o["phases"][-1]["phase"] == "coast", o["phases"]
assert "_".join(p["phase"] for p in o["phases"]) == o["structure"], o["structure"]
assert o["direct_check"]["gap_m"] > 0, o["direct_check"]
assert o["broken_limits"] == [] and o["loads"]["max_dynamic_pressure_Pa"] <= 50000 * (1 + 1e-6)
assert o["limits_active"] == ["vehicle.max_acceleration_g", "vehicle.max_dynamic_pressure_Pa"], o
assert row_limits(sys.argv[2]) == "vehicle.max_acceleration_g;vehicle.max_dynamic_pressure_Pa"
row = [r for r in csv.DictReader(open(sys.argv[2])) if r["strategy"] == "optimal"][0]
assert float(row["apogee_m"]) == o["apogee_m"], row
assert row["search_evaluations"] == str(n["flights"]), row
assert row["search_status"] == "switching times stationary", row
sim = json.load(open(sys.argv[3]))["cases"][0]
assert sim["optimal"]["method"] == "shooting", sim["optimal"]["method"]
assert sim["summary"]["shooting"]["apogee_m"] == o["apogee_m"], sim["summary"]
assert abs(sim["series"]["h_m"][-1] - o["apogee_m"]) < 1e-6 * o["apogee_m"]
PY

if [ "$failures" -ne 0 ]; then
  echo "$failures check(s) failed"
  exit 1
fi
echo "PASS: optimal strategy through the CLI"
