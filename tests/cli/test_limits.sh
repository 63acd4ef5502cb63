#!/usr/bin/env bash
# Flight limits from the command line (docs/reference/limits.md): a sweep over a limit, the
# infeasible CSV row, the loads in every strategy, the max-q structure in simulate (the paper's
# model and U.S. 1976 air).
#   bash test_limits.sh /path/to/apogee /path/to/source_root
set -u
APOGEE=$(realpath "${1:?usage: test_limits.sh APOGEE SOURCE_ROOT}")
ROOT=$(realpath "${2:?usage: test_limits.sh APOGEE SOURCE_ROOT}")
[ -x "$APOGEE" ] || { echo "SKIP: $APOGEE is not executable"; exit 77; }
command -v python3 >/dev/null || { echo "SKIP: python3 is needed to read the JSON"; exit 77; }
WORK=$(mktemp -d "${TMPDIR:-/tmp}/apogee-limits.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# A sweep over max-q on the paper's case at r = 6 (constant q and flow only: fast).
"$APOGEE" optimize --set vehicle.mass_ratio=6 --set vehicle.max_dynamic_pressure_Pa=60000,150000,1e9 \
  --strategy constant-q,constant-mdot -o "$WORK/sweep.json" || fail "a sweep over max-q"
"$APOGEE" optimize --set vehicle.mass_ratio=6 --set vehicle.max_dynamic_pressure_Pa=60000,150000,1e9 \
  --strategy constant-q,constant-mdot --format csv -o "$WORK/sweep.csv" || fail "the sweep, CSV"
# The paper's max-q structure in simulate.
"$APOGEE" simulate --set vehicle.mass_ratio=6 --set vehicle.max_dynamic_pressure_Pa=80000 \
  --strategy optimal --format json -o "$WORK/maxq.json" || fail "simulate the max-q optimum"
# The same structure in U.S. 1976 air, from the necessary conditions.
"$APOGEE" simulate "$ROOT/configs/us1976.json" --set vehicle.mass_ratio=4 \
  --set vehicle.max_dynamic_pressure_Pa=50000 --strategy optimal --format json \
  -o "$WORK/maxq_us1976.json" || fail "simulate the max-q optimum in U.S. 1976 air"
"$APOGEE" optimize --set vehicle.mass_ratio=1.5:2:0.5 -o "$WORK/free.json" || fail "no limits"
# A range sweep of limit keys (LO:HI:STEP; the cases in schema order, vehicle before engine):
# each case keeps within its own limits, and the bounded optimal programs are flyable.
"$APOGEE" optimize --set vehicle.mass_ratio=6 --set engine.max_thrust_to_weight=3:5:1 \
  --set vehicle.max_acceleration_g=4:6:2 -o "$WORK/range.json" 2>"$WORK/range.err" ||
  fail "a range sweep of the limits"
[ ! -s "$WORK/range.err" ] || fail "a bounded sweep notes impulse-like programs: $(cat "$WORK/range.err")"
# simulate without --q / --mass-flow flies the optimum optimize reports within the limits (it
# flew the unlimited one, q 1210.9 m/s and 230 kPa against a 50 kPa limit, with exit 0). Where
# no burn keeps within them (constant flow at 50 kPa in the paper's air: the mildest flow
# reaches 149 kPa) the case fails with that reason, exit 4.
"$APOGEE" simulate --set vehicle.mass_ratio=4 --set vehicle.max_dynamic_pressure_Pa=50000 \
  --strategy constant-mdot --format json >"$WORK/inf.json" 2>"$WORK/inf.err"
[ $? -eq 4 ] || fail "simulate of an infeasible limited constant flow exits 4"
grep -q '"status": "failed"' "$WORK/inf.json" || fail "... the case is failed in its place"
grep -q 'constant mass flow: ' "$WORK/inf.err" || fail "... saying why: $(cat "$WORK/inf.err")"
for strategy in constant-q constant-mdot; do
  for spec in "" "$ROOT/configs/us1976.json"; do
    [ "$strategy$spec" = constant-mdot ] && continue  # infeasible, above
    "$APOGEE" optimize $spec --set vehicle.mass_ratio=4 --set vehicle.max_dynamic_pressure_Pa=50000 \
      --strategy $strategy -o "$WORK/lim-opt.json" || fail "optimize $strategy within 50 kPa ($spec)"
    "$APOGEE" simulate $spec --set vehicle.mass_ratio=4 --set vehicle.max_dynamic_pressure_Pa=50000 \
      --strategy $strategy --format json -o "$WORK/lim-sim.json" || fail "simulate $strategy within 50 kPa"
    python3 - "$WORK" "$strategy" <<'PY' || fail "simulate $strategy flies optimize's limited optimum ($spec)"
import json, sys
w, strategy = sys.argv[1], sys.argv[2].replace("-", "_")
opt = json.load(open(f"{w}/lim-opt.json"))["cases"][0][strategy]
sim = json.load(open(f"{w}/lim-sim.json"))["cases"][0]
key = "q_m_s" if strategy == "constant_q" else "mass_flow_kg_s"
assert sim[key] == opt[key], (sim[key], opt[key])
assert max(sim["series"]["dynamic_pressure_Pa"]) <= 50000 * (1 + 1e-5), max(sim["series"]["dynamic_pressure_Pa"])
PY
  done
done
python3 - "$WORK" <<'PY' || fail "the limits' outputs"
import csv, json, sys
w = sys.argv[1]
cases = json.load(open(f"{w}/sweep.json"))["cases"]
assert [c["parameters"]["vehicle.max_dynamic_pressure_Pa"] for c in cases] == [60000, 150000, 1e9]
q = [c["constant_q"] for c in cases]
# 60 kPa binds constant q; 150 kPa and 1e9 Pa do not (its peak is below 150 kPa): unchanged.
assert q[0]["limits"]["active"] == "vehicle.max_dynamic_pressure_Pa", q[0]["limits"]
assert abs(q[0]["loads"]["max_dynamic_pressure_Pa"] - 60000) < 60000 * 1e-6
assert q[1]["limits"]["active"] is None and q[2]["limits"]["active"] is None
assert q[1]["apogee_m"] == q[2]["apogee_m"] and q[0]["apogee_m"] < q[1]["apogee_m"]
# (the unconstrained flight is the adaptive integrator's, the reported one the closed form)
assert abs(q[1]["limits"]["unconstrained"]["apogee_m"] - q[1]["apogee_m"]) < 1e-6 * q[1]["apogee_m"]
f = [c["constant_mdot"] for c in cases]
assert f[0]["status"] == "infeasible" and "no constant-flow burn keeps within" in f[0]["error"]
rows = list(csv.DictReader(open(f"{w}/sweep.csv")))
bad = [r for r in rows if r["status"] == "infeasible"]
assert len(bad) >= 1 and bad[0]["strategy"] == "constant_mdot" and bad[0]["apogee_m"] == ""
assert len({len(r) for r in rows}) == 1
sim = json.load(open(f"{w}/maxq.json"))["cases"][0]
assert sim["optimal"]["structure"] == "impulse_max_q_arc_coast", sim["optimal"]["structure"]
phases = sim["series"]["phase"]
assert phases[0] == "impulse" and "max_q" in phases and "arc" in phases and phases[-1] == "coast"
qs = sim["series"]["dynamic_pressure_Pa"]
assert max(qs) <= 80000 * (1 + 1e-9), max(qs)
sim = json.load(open(f"{w}/maxq_us1976.json"))["cases"][0]
assert sim["optimal"]["method"] == "indirect", sim["optimal"]
assert sim["optimal"]["structure"] == "impulse_max_q_arc_coast", sim["optimal"]["structure"]
s = sim["series"]
on_limit = [q for q, p in zip(s["dynamic_pressure_Pa"], s["phase"]) if p == "max_q"]
assert len(on_limit) > 10 and all(abs(q / 50000 - 1) < 1e-6 for q in on_limit), on_limit[:5]
assert max(s["dynamic_pressure_Pa"]) <= 50000 * (1 + 1e-6)
cases = json.load(open(f"{w}/range.json"))["cases"]
assert [(c["parameters"]["engine.max_thrust_to_weight"], c["parameters"]["vehicle.max_acceleration_g"])
        for c in cases] == [(3, 4), (4, 4), (5, 4), (3, 6), (4, 6), (5, 6)], [c["parameters"] for c in cases]
for c in cases:
    tw, ag = c["parameters"]["engine.max_thrust_to_weight"], c["parameters"]["vehicle.max_acceleration_g"]
    for s in ("constant_q", "constant_mdot", "optimal"):
        loads = c[s]["loads"]
        assert loads["max_acceleration_g"] <= ag * (1 + 1e-5), (tw, ag, s, loads)
    assert c["optimal"]["flyable"] is True and not c["optimal"].get("broken_limits"), c["optimal"]
for c in json.load(open(f"{w}/free.json"))["cases"]:
    for s in ("constant_q", "constant_mdot", "optimal"):
        loads = c[s]["loads"]
        assert "limits" not in c[s]
        assert loads["max_dynamic_pressure_Pa"] > 0 and loads["max_mach"] > 0, (s, loads)
    assert c["optimal"]["flyable"] is False and "impulse" in c["optimal"]["warning"]
PY
[ $failures -eq 0 ] || { echo "$failures check(s) failed"; exit 1; }
echo "all limit checks passed"
