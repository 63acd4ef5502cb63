#!/usr/bin/env bash
# The flight from an inclined rail in wind from the command line (docs/theory/plane.md): its
# keys' rules (exit 2 naming the key), the launch plane's columns only where the spec has a
# launch or wind section, the optimal program failing alone, the apogee curve, the landing
# point's statistics in dispersion, and sizing in the plane.
#   bash test_plane.sh /path/to/apogee /path/to/source_root
set -u
APOGEE=$(realpath "${1:?usage: test_plane.sh APOGEE SOURCE_ROOT}")
ROOT=$(realpath "${2:?usage: test_plane.sh APOGEE SOURCE_ROOT}")
[ -x "$APOGEE" ] || { echo "SKIP: $APOGEE is not executable"; exit 77; }
command -v python3 >/dev/null || { echo "SKIP: python3 is needed to read the JSON"; exit 77; }
WORK=$(mktemp -d "${TMPDIR:-/tmp}/apogee-plane.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

M1670="$ROOT/configs/motor_m1670.json"
ROCKET=(--set vehicle.dry_mass_kg=8 --set vehicle.diameter_m=0.098)
FINS=(--set vehicle.normal_force_slope_per_rad=10 --set vehicle.static_margin_cal=1.85
      --set vehicle.pitch_damping_m2=5.1 --set vehicle.pitch_inertia_kg_m2=7.6)
RAIL=(--set launch.elevation_deg=85 --set launch.rail_length_m=2)

# refused CASE FRAGMENT ARGS...: exit 2, stderr naming FRAGMENT, no output file.
refused() {
  local name=$1 fragment=$2
  shift 2
  "$APOGEE" optimize "$@" -o "$WORK/$name.json" 2>"$WORK/$name.err"
  local rc=$?
  [ "$rc" -eq 2 ] || fail "$name: exit $rc, expected 2"
  grep -qF -- "$fragment" "$WORK/$name.err" || fail "$name: stderr lacks '$fragment': $(head -c 300 "$WORK/$name.err")"
  [ ! -e "$WORK/$name.json" ] || fail "$name: an output file was written"
}
refused wind_without_fins "normal_force_slope_per_rad" "$M1670" "${ROCKET[@]}" "${RAIL[@]}" \
  --set wind.speed_m_s=5
refused some_fins "pitch_inertia_kg_m2" "$M1670" "${ROCKET[@]}" "${RAIL[@]}" \
  --set vehicle.normal_force_slope_per_rad=10
refused flat_rail "elevation_deg must be in (0, 90]" "$M1670" "${ROCKET[@]}" \
  --set launch.elevation_deg=0
refused negative_rail "rail_length_m must be >= 0" "$M1670" "${ROCKET[@]}" \
  --set launch.rail_length_m=-1
refused eng_size "header gives the motor's diameter" "$M1670" "${ROCKET[@]}" "${RAIL[@]}" \
  --set engine.motor_diameter_m=0.075
refused propellant_size "engine.motor_diameter_m" --set vehicle.mass_ratio=4 "${RAIL[@]}" \
  "${FINS[@]}"
printf '%s\n' '{"vehicle": {"dry_mass_kg": 8, "diameter_m": 0.098, "drag_coefficient": 0.5,
  "normal_force_slope_per_rad": 10, "static_margin_cal": 1.85, "pitch_damping_m2": 5.1,
  "pitch_inertia_kg_m2": 7.6}, "engine": {"thrust_curve": "'"$ROOT"'/configs/motors/Cesaroni_M1670.eng"},
  "atmosphere": {"model": "us1976", "launch_altitude_m": 1400},
  "wind": {"speed_m_s": {"altitude_m": [0, 100, 100], "speed_m_s": [1, 2, 3]}}}' >"$WORK/table.json"
refused wind_table_rows "/wind/speed_m_s/altitude_m/2" "$WORK/table.json"

# The launch plane's columns: in a plane spec's CSV, not in a vertical one's.
STRATS=(--strategy constant-mdot,thrust-curve)
"$APOGEE" optimize "$M1670" "${ROCKET[@]}" "${RAIL[@]}" "${FINS[@]}" --set wind.speed_m_s=5 \
  "${STRATS[@]}" --format csv -o "$WORK/plane.csv" || fail "a plane spec's CSV"
"$APOGEE" optimize "$M1670" "${ROCKET[@]}" "${STRATS[@]}" --format csv -o "$WORK/vertical.csv" \
  || fail "a vertical spec's CSV"
head -1 "$WORK/plane.csv" | grep -q ",downrange_at_apogee_m,rail_exit_velocity_m_s," \
  || fail "the plane CSV lacks the launch plane's columns"
head -1 "$WORK/vertical.csv" | grep -q "downrange_at_apogee_m" \
  && fail "the vertical CSV has the launch plane's columns"
# Every row as long as the header, the plane's cells filled.
python3 - "$WORK/plane.csv" <<'PY' || fail "the plane CSV's rows"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 3, len(rows)
for r in rows:
    assert None not in r, r
    assert float(r["rail_exit_velocity_m_s"]) > 10, r
    assert 0 < float(r["downrange_at_apogee_m"]) < float(r["impact_range_m"]), r
PY
# A sweep over the elevation that includes 90: straight up the rail, downrange and impact are 0.
"$APOGEE" optimize "$M1670" "${ROCKET[@]}" --set launch.elevation_deg=85,90 --set launch.rail_length_m=2 "${STRATS[@]}" \
  --format csv -o "$WORK/sweep.csv" 2>"$WORK/sweep.err" || true
python3 - "$WORK/sweep.csv" <<'PY' || fail "the elevation sweep"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 6, len(rows)
lean = [r for r in rows if r["launch.elevation_deg"] == "85"]
up = [r for r in rows if r["launch.elevation_deg"] == "90"]
assert all(r["impact_range_m"] for r in lean), lean
assert all(float(r["impact_range_m"]) == 0 == float(r["downrange_at_apogee_m"]) for r in up), up
assert all(float(a["apogee_m"]) < float(b["apogee_m"]) for a, b in zip(lean, up)), rows
PY

# The optimal program fails alone (exit 4), the others flown.
"$APOGEE" optimize "$M1670" "${ROCKET[@]}" "${RAIL[@]}" --format json -o "$WORK/all.json" \
  2>"$WORK/all.err"
rc=$?
[ "$rc" -eq 4 ] || fail "the optimal program in the plane: exit $rc, expected 4"
python3 - "$WORK/all.json" <<'PY' || fail "the optimal program fails alone"
import json, sys
d = json.load(open(sys.argv[1]))
c = d["cases"][0]
assert c["optimal"]["status"] == "failed" and "inclined rail" in c["optimal"]["error"], c["optimal"]
# The assumptions say how the plane is flown, not the vertical flight's dense output.
said = " ".join(d["meta"]["assumptions"])
assert "dense output" not in said and "impact (z = 0)" in said and "K(z, |w|)" in said, said
assert c["constant_mdot"]["status"] == "ok" and c["thrust_curve"]["status"] == "ok", c
PY

# The apogee curve in the plane (Eqs. 30-31 on the plane's flights): constant flow at the flow
# whose burnout speed is (1 + phi) v_r,opt, constant q at (1 + phi) q_opt; phi = 0 is the
# optimum optimize reports, and every other point flies lower.
for s in constant-mdot constant-q; do
  "$APOGEE" curve "$M1670" "${ROCKET[@]}" "${RAIL[@]}" "${FINS[@]}" --set wind.speed_m_s=5 \
    --strategy "$s" --phi -20:20:5 --format json -o "$WORK/curve-$s.json" \
    || fail "apogee curve $s in the plane"
  "$APOGEE" optimize "$M1670" "${ROCKET[@]}" "${RAIL[@]}" "${FINS[@]}" --set wind.speed_m_s=5 \
    --strategy "$s" --format json -o "$WORK/curve-opt-$s.json" || fail "optimize $s in the plane"
  python3 - "$WORK/curve-$s.json" "$WORK/curve-opt-$s.json" "$s" <<'PY' || fail "the plane's curve of $s"
import json, sys
c = json.load(open(sys.argv[1]))["cases"][0]
key = sys.argv[3].replace("-", "_")
best = json.load(open(sys.argv[2]))["cases"][0][key]
points = {p["phi_percent"]: p for p in c["points"]}
assert len(points) == 9, c
top = points[0]["apogee_m"]
assert abs(top - best["apogee_m"]) <= 1e-9 * top, (top, best["apogee_m"])
for phi, p in points.items():
    if key == "constant_mdot":  # Eq. 31: the root of v_r(mdot) = (1 + phi) v_r,opt
        target = (1 + phi / 100) * c["optimum_burnout_velocity_m_s"]
        assert abs(p["burnout_velocity_m_s"] - target) <= 1e-6 * target, (phi, p, target)
    else:  # Eq. 30
        q_opt = c["optimum_q_m_s"]
        assert abs(q_opt - best["q_m_s"]) <= 1e-12 * q_opt, (q_opt, best["q_m_s"])
        assert abs(p["q_m_s"] - (1 + phi / 100) * q_opt) <= 1e-12 * q_opt, p
    if phi:
        assert p["apogee_m"] < top, (phi, p["apogee_m"], top)
PY
done

# The landing point's statistics in dispersion.
"$APOGEE" dispersion "$M1670" "${ROCKET[@]}" "${RAIL[@]}" "${FINS[@]}" --set wind.speed_m_s=0 \
  --vary wind.speed_m_s=normal:0:3 --samples 40 --strategy thrust-curve -o "$WORK/disp.json" \
  || fail "a dispersion of the landing point"
python3 - "$WORK/disp.json" <<'PY' || fail "the landing point's statistics"
import json, sys
s = json.load(open(sys.argv[1]))["strategies"][0]
for q in ("apogee_m", "downrange_at_apogee_m", "impact_range_m"):
    assert s[q]["count"] == 40, (q, s[q])
assert s["impact_range_m"]["sd"] > 10, s["impact_range_m"]
PY
# The table shows the impact range's statistics, the same numbers as the JSON's (to the metre).
"$APOGEE" dispersion "$M1670" "${ROCKET[@]}" "${RAIL[@]}" "${FINS[@]}" --set wind.speed_m_s=0 \
  --vary wind.speed_m_s=normal:0:3 --samples 40 --strategy thrust-curve --format table \
  -o "$WORK/disp.txt" || fail "a dispersion table of the landing point"
python3 - "$WORK/disp.json" "$WORK/disp.txt" <<'PY' || fail "the landing point in the table"
import json, sys
s = json.load(open(sys.argv[1]))["strategies"][0]["impact_range_m"]
head, row = open(sys.argv[2]).read().splitlines()[:2]
names = [h.strip() for h in head.split("  ") if h.strip()]
cells = row.split()
shown = dict(zip(names[-6:-2], cells[-8:-4]))  # before "0 of 40" and the note "-"
for name, value in (("impact mean m", s["mean"]), ("impact sd m", s["sd"]),
                    ("impact p5 m", s["p5"]), ("impact p95 m", s["p95"])):
    assert abs(float(shown[name]) - value) <= 0.5, (name, shown, value)
PY
"$APOGEE" dispersion --vary vehicle.drag_coefficient=normal:0.9:0.05 --samples 5 \
  --set vehicle.mass_ratio=4 --strategy constant-q -o "$WORK/vdisp.json" || fail "vertical dispersion"
python3 -c 'import json,sys; s=json.load(open(sys.argv[1]))["strategies"][0]; assert "impact_range_m" not in s, s' \
  "$WORK/vdisp.json" || fail "a vertical dispersion has the landing point's statistics"
"$APOGEE" dispersion --vary vehicle.drag_coefficient=normal:0.9:0.05 --samples 5 \
  --set vehicle.mass_ratio=4 --strategy constant-q --format table | grep -q "impact" \
  && fail "a vertical dispersion's table has the landing point's columns"

# Sizing in the plane: the ballast that flies the motor to 4500 m at 85 degrees in 5 m/s of
# wind; the apogee optimize flies at the value it reports is the target.
"$APOGEE" size "$M1670" "${ROCKET[@]}" "${RAIL[@]}" "${FINS[@]}" --set wind.speed_m_s=5 \
  --strategy thrust-curve --target-apogee-m 4500 --format json -o "$WORK/size.json" \
  || fail "sizing in the plane"
mass=$(python3 -c 'import json,sys; print(repr(json.load(open(sys.argv[1]))["strategies"][0]["value"]))' \
  "$WORK/size.json")
"$APOGEE" optimize "$M1670" --set vehicle.dry_mass_kg="$mass" --set vehicle.diameter_m=0.098 \
  "${RAIL[@]}" "${FINS[@]}" --set wind.speed_m_s=5 --strategy thrust-curve --format json \
  -o "$WORK/sized.json" || fail "the sized rocket"
python3 - "$WORK/size.json" "$WORK/sized.json" <<'PY' || fail "the sized rocket reaches the target"
import json, sys
s = json.load(open(sys.argv[1]))["strategies"][0]
flown = json.load(open(sys.argv[2]))["cases"][0]["thrust_curve"]
assert s["status"] == "ok" and 8 < s["value"] < 20, s
assert abs(flown["apogee_m"] - 4500) <= s["apogee_tolerance_m"], (flown["apogee_m"], s)
assert flown["impact_range_m"] > 0, flown
PY

[ "$failures" -eq 0 ] || { echo "$failures failure(s)"; exit 1; }
echo "ok"
