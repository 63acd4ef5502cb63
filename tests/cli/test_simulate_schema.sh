#!/usr/bin/env bash
# One time-series schema (docs/reference/outputs.md, "simulate"): for every strategy on the paper's
# model and on U.S. 1976 air, `apogee simulate` prints the same common columns, in the same order,
# in CSV and in JSON; model-specific solutions only as extra columns after them. The derived
# columns are checked against the physics independently of the code that fills them:
#   drag_N = K v^2 and dynamic_pressure_Pa = rho v^2 / 2 with K and rho from `derived`, and
#   mach = v / sqrt(1.4 R T) (paper model: constant air at 300 K, R 287.05 J/(kg K));
#   a_m_s2 (the sensed acceleration (T - D) / m) against the kinematics: dv/dt + g(h) by
#   central differences of the printed v(t) over the burn (paper: g = 9.80665; U.S. 1976:
#   g_s (R / (R + h))^2).
# Usage: bash test_simulate_schema.sh /path/to/apogee /path/to/source_root
# Exit 0: pass; non-zero: fail; 77: skipped.
set -u

APOGEE=${1:?usage: test_simulate_schema.sh APOGEE SOURCE_ROOT}
ROOT=${2:?usage: test_simulate_schema.sh APOGEE SOURCE_ROOT}
[ -x "$APOGEE" ] || { echo "SKIP: $APOGEE is not executable"; exit 77; }
command -v python3 >/dev/null || { echo "SKIP: python3 is needed to read the output"; exit 77; }

WORK=$(mktemp -d "${TMPDIR:-/tmp}/apogee-schema.XXXXXX") || exit 1
trap 'rm -rf "$WORK"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

for model in paper us1976; do
  spec_args=(--set vehicle.mass_ratio=4)
  [ "$model" = us1976 ] && spec_args=("$ROOT/configs/us1976.json" "${spec_args[@]}")
  for strategy in constant-q constant-mdot optimal; do
    name=$model-$strategy
    "$APOGEE" simulate "${spec_args[@]}" --strategy "$strategy" -o "$WORK/$name.csv" \
      || { fail "$name: simulate (CSV)"; continue; }
    "$APOGEE" simulate "${spec_args[@]}" --strategy "$strategy" --format json \
      -o "$WORK/$name.json" || { fail "$name: simulate (JSON)"; continue; }
    python3 - "$WORK/$name.csv" "$WORK/$name.json" "$model" <<'PY' && echo "ok: $name" \
      || fail "$name"
import csv, json, math, sys
csv_path, json_path, model = sys.argv[1:4]
common = ["t_s", "mass_kg", "mass_flow_kg_s", "thrust_N", "v_m_s", "h_m", "a_m_s2", "mach",
          "dynamic_pressure_Pa", "drag_N", "phase"]
header = open(csv_path).readline().strip().split(",")
assert header[:2] == ["case", "strategy"], header
assert header[2:2 + len(common)] == common, header
assert header[-2:] == ["status", "error"], header  # schema 3: each row's case status
extras = header[2 + len(common):-2]
doc = json.load(open(json_path))
series = doc["cases"][0]["series"]
assert list(series)[:len(common)] == common, list(series)
assert list(series)[len(common):] == extras, (list(series), extras)
assert doc["meta"]["schema_version"] == 3
assert doc["cases"][0]["status"] == "ok", doc["cases"][0].get("status")

rows = list(csv.DictReader(open(csv_path)))
f = lambda r, k: float(r[k])
derived = doc["cases"][0]["derived"]
g0 = 9.80665
for r in rows:
    v, h = f(r, "v_m_s"), f(r, "h_m")
    assert abs(f(r, "a_m_s2") - (f(r, "thrust_N") - f(r, "drag_N")) / f(r, "mass_kg")) <= \
        1e-9 * (1 + abs(f(r, "a_m_s2"))), r
    if model == "paper":
        K, rho = derived["drag_constant_kg_m"], derived["air_density_kg_m3"]
        assert abs(f(r, "drag_N") - K * v * v) <= 1e-12 * (1 + K * v * v), r
        assert abs(f(r, "dynamic_pressure_Pa") - 0.5 * rho * v * v) <= 1e-12 * (1 + rho * v * v), r
        assert abs(f(r, "mach") - v / math.sqrt(1.4 * 287.05 * 300.0)) <= 1e-12 * (1 + v), r
    else:
        assert f(r, "mach") >= 0 and f(r, "dynamic_pressure_Pa") >= 0 and f(r, "drag_N") >= 0, r

# Kinematics: over the burn, dv/dt (central differences of the printed velocity) = a - g(h).
def gravity(h):
    return g0 if model == "paper" else g0 * (6371000.0 / (6371000.0 + h)) ** 2
burn = [r for r in rows if r["phase"] in ("burn", "boost", "arc")]
worst, checked = 0.0, 0
for a, b, c in zip(burn, burn[1:], burn[2:]):
    h1, h2 = f(b, "t_s") - f(a, "t_s"), f(c, "t_s") - f(b, "t_s")
    if h1 <= 0 or h2 <= 0:
        continue
    m1, m2, m3 = (f(r, "mass_flow_kg_s") for r in (a, b, c))
    if abs(m1 - 2 * m2 + m3) > 0.5 * abs(m3 - m1) + 1e-12 * m2:
        continue  # a jump of the program (a segment boundary): no derivative there
    # The second-order three-point derivative on uneven steps.
    va, vb, vc = f(a, "v_m_s"), f(b, "v_m_s"), f(c, "v_m_s")
    dvdt = (-h2 / (h1 * (h1 + h2)) * va + (h2 - h1) / (h1 * h2) * vb
            + h1 / (h2 * (h1 + h2)) * vc)
    kinematic = f(b, "a_m_s2") - gravity(f(b, "h_m"))
    worst = max(worst, abs(dvdt - kinematic) / (abs(f(b, "a_m_s2")) + g0))
    checked += 1
# The three-point rule on the implicit scheme's nodes (N = 100) or the integrator's steps errs
# by O(dt^2 d3v/dt3) plus the scheme's own O(dt^2): measured 1e-7 to 8e-4 of the acceleration scale; 3e-3 leaves room for it, while a wrong drag, thrust or gravity term shifts it by 1e-2 or more.
assert checked > 0.8 * (len(burn) - 2) and worst < 3e-3, (len(burn), checked, worst)
print(f"  {len(rows)} rows, extras {extras}, kinematic mismatch {worst:.1e} of (|a| + g) "
      f"at {checked} burn rows")
PY
  done
done

if [ "$failures" -ne 0 ]; then
  echo "$failures check(s) failed"
  exit 1
fi
echo "PASS: one time-series schema for every strategy and model"
