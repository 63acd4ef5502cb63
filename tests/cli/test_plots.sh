#!/usr/bin/env bash
# scripts/plot draws each kind of apogee output (simulate CSV and JSON, several files overlaid,
# optimize against one swept leaf with a failed point and against two with infeasible points,
# read from standard input, dispersion from the summary and from the samples, curve, simulate
# --summary, size) and the pictures hold their panels' axis labels, legend entries and titles
# (checked in the SVG's text, tests/cli/svg_texts.py), with every line inside its panel; every
# field the pictures read is one `apogee fields` lists; the scripts/plot command lines of docs/reference/figures.md
# run; bad input is exit 2 naming the file, never a traceback or a partial picture.
# scripts/plot_figures.py draws every README figure through the same code. Needs Debian's
# python3-matplotlib: without it the test FAILS (scripts/test installs it), it does not skip.
#   bash test_plots.sh /path/to/apogee /path/to/source_root
set -uo pipefail
apogee=${1:?usage: test_plots.sh APOGEE SOURCE_ROOT}
root=${2:?usage: test_plots.sh APOGEE SOURCE_ROOT}
apogee=$(cd "$(dirname "$apogee")" && pwd)/$(basename "$apogee")
root=$(cd "$root" && pwd)
python=/usr/bin/python3
plot=$root/scripts/plot
texts=$root/tests/cli/svg_texts.py

if ! [ -x "$python" ] || ! "$python" -c 'import matplotlib' >/dev/null 2>&1; then
  echo "FAIL: Debian's python3-matplotlib is missing (scripts/setup --with-plots installs it; scripts/test does)"
  exit 1
fi

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 1
# Each check appends one line to results (the pictures are drawn two at a time, in background
# jobs: loading matplotlib takes most of a second).
: >results
ok() { echo "ok: $*" | tee -a results; }
bad() { echo "FAIL: $*" | tee -a results; }
background() {
  "$@" &
  while [ "$(jobs -rp | wc -l)" -ge 2 ]; do wait -n; done
}

# draws NAME OUT.svg "EXPECT..." -- PLOT-ARGS: scripts/plot writes OUT.svg and its text holds every
# EXPECT (svg_texts.py: TEXT contained, N*TEXT exactly N times, !TEXT absent).
draw_and_check() {
  local name=$1 svg=$2 expects=$3
  shift 4
  if ! "$plot" "$@" -o "$svg" >"$svg.log" 2>&1; then bad "$name: scripts/plot failed: $(cat "$svg.log")"; return; fi
  local expect=()
  while IFS= read -r line; do [ -n "$line" ] && expect+=("$line"); done <<<"$expects"
  if msg=$("$python" "$texts" "$svg" "${expect[@]}" 2>&1); then ok "$name"; else bad "$name: $msg"; fi
}
draws() { background draw_and_check "$@"; }

# A spec with the three limits: the simulate pictures draw them as lines.
"$python" - "$root/configs/us1976.json" limits.json <<'PY'
import json, sys
spec = json.load(open(sys.argv[1]))
spec["vehicle"].update(mass_ratio=[4, 6], max_acceleration_g=12, max_dynamic_pressure_Pa=50000)
spec["engine"]["max_thrust_to_weight"] = 8
spec["description"] = "limits test: " + spec["description"]
json.dump(spec, open(sys.argv[2], "w"))
PY
motor=$root/configs/motor_m1670.json
"$apogee" simulate limits.json -o sim.csv || bad "simulate CSV"
"$apogee" simulate limits.json --strategy constant-mdot -o sim_mdot.csv || bad "simulate CSV, constant flow"
"$apogee" simulate limits.json --strategy optimal --format json -o sim.json || bad "simulate JSON"
"$apogee" simulate "$motor" --strategy thrust-curve --format json -o motor1.json || bad "simulate motor"
"$apogee" simulate "$motor" --strategy thrust-curve --time-scale 2 --format json -o motor2.json || bad "simulate motor x2"
"$apogee" simulate "$motor" --strategy constant-mdot --format json -o motor_mdot.json || bad "simulate motor mdot"
"$apogee" simulate "$motor" --set vehicle.dry_mass_kg=8 --set vehicle.diameter_m=0.098 \
  --set launch.elevation_deg=85 --set launch.rail_length_m=2 --set wind.speed_m_s=5 \
  --set vehicle.normal_force_slope_per_rad=10 --set vehicle.static_margin_cal=1.85 \
  --set vehicle.pitch_damping_m2=5.1 --set vehicle.pitch_inertia_kg_m2=7.6 \
  --strategy thrust-curve -o plane.csv || bad "simulate from an inclined rail in wind"
"$apogee" optimize --set vehicle.mass_ratio=4 --set vehicle.drag_coefficient=0.3,0,0.6,0.9 --quiet \
  --format csv -o failed.csv 2>/dev/null; [ $? = 4 ] || bad "optimize with a failed point: exit 4 expected"
"$apogee" optimize --set vehicle.mass_ratio=4 --set vehicle.drag_coefficient=0.3,0,0.6,0.9 --quiet \
  --format json -o failed.json 2>/dev/null; [ $? = 4 ] || bad "optimize JSON with a failed point: exit 4 expected"
"$apogee" optimize "$root/configs/us1976.json" --set vehicle.mass_ratio=3:6:1 --quiet \
  --set vehicle.max_dynamic_pressure_Pa=20000,50000 --strategy constant-q,constant-mdot --format jsonl \
  -o two.jsonl || bad "optimize, two swept leaves"
"$apogee" dispersion --set vehicle.mass_ratio=6 --vary vehicle.drag_coefficient=normal:0.9:0.05 \
  --vary vehicle.dry_mass_kg=uniform:190:210 --samples 400 --seed 1 --samples-out samples.csv \
  -o dispersion.json || bad "dispersion"
"$apogee" dispersion --set vehicle.mass_ratio=6 --vary vehicle.drag_coefficient=normal:0.9:0.05 \
  --samples 200 --seed 2 --samples-out samples.jsonl -o dispersion2.json || bad "dispersion, JSON Lines samples"
"$apogee" curve --strategy constant-mdot --phi=-30:30:10 --set vehicle.mass_ratio=4,6 -o curve.csv || bad "curve"
"$apogee" simulate --summary --set vehicle.mass_ratio=4,6 -o summary.csv || bad "simulate --summary"
"$apogee" size --target-apogee-m 40000 --set vehicle.mass_ratio=6 -o size.json || bad "size"

# scripts/plot_figures.py draws every README figure (a small case), while scripts/plot runs.
figures_run() {
  if "$python" "$root/scripts/plot_figures.py" --apogee "$apogee" --out figs --svg \
       --set vehicle.mass_ratio=4,6 --phi=-30:30:5 --samples 1000 >figs.log 2>&1; then
    ok "plot_figures.py exits 0"
  else
    bad "plot_figures.py failed: $(cat figs.log)"
  fi
}
us1976_run() {
  if "$python" "$root/scripts/plot_figures.py" --apogee "$apogee" --out us1976 --spec "$root/configs/us1976.json" \
       --set vehicle.mass_ratio=4 --only fig1_constant_q_burn >us1976.log 2>&1 && [ -s us1976/fig1_constant_q_burn.png ]; then
    ok "figure 1 draws from a U.S. 1976 spec (no closed-form columns)"
  else
    bad "figure 1 from a U.S. 1976 spec: $(cat us1976.log)"
  fi
}
background figures_run
background us1976_run

panels='Altitude h (km)
Velocity v (m/s)
Acceleration (T − D)/m (g)
Mach number M (-)
Dynamic pressure q (kPa)
Thrust T (kN)
6*Time t (s)
burnout
max-q
apogee
!case 0
!in this output'

draws "simulate CSV with --spec: its description as the title, its limits as lines" sim_spec.svg \
  "$panels
limits test: the paper's vehicle
limit: max acceleration = 12 g
limit: max dynamic pressure = 50000 Pa
limit: max thrust to weight = 8 launch weights
the spec's limit" -- sim.csv --spec limits.json
draws "simulate JSON: the limits and the title from meta" sim_json.svg \
  "$panels
1*optimal program, mass ratio = 4
limits test: the paper's vehicle
limit: max dynamic pressure = 50000 Pa
limit: max acceleration = 12 g" -- sim.json
draws "simulate, three files overlaid: named by strategy, motor and time scale" motors.svg \
  "$panels
1*thrust curve, M1670-BS, time scale 1
1*thrust curve, M1670-BS, time scale 2
1*constant mass flow, M1670-BS
a 4-inch rocket (5 kg without its motor)" -- motor1.json motor2.json motor_mdot.json
draws "simulate CSV, strategies and cases overlaid: a colour per case, a line style per strategy; no meta: no limits" \
  overlay.svg "$panels
1*constant q
1*constant mass flow
1*mass ratio = 4
1*mass ratio = 6
sim.csv; sim_mdot.csv
!limit" -- sim.csv sim_mdot.csv

for fmt in csv json; do
  draws "optimize $fmt, one swept leaf: a line per strategy, the failed point said" failed_$fmt.svg \
    "Drag coefficient, vehicle.drag_coefficient (-)
Apogee above the launch site (km)
1*constant q (failed at 1 of 4 points: gaps, x)
1*constant mass flow
1*optimal program" -- failed.$fmt
done
draw_and_check "optimize JSON Lines on standard input, two swept leaves: a panel per strategy, a line per value of the second, the infeasible points said" two.svg \
  "2*Mass ratio, vehicle.mass_ratio (-)
2*Apogee above the launch site (km)
1*constant q
1*constant mass flow
1*max dynamic pressure = 20000 Pa (infeasible at 3 of 4 points: gaps, x)
1*max dynamic pressure = 20000 Pa
2*max dynamic pressure = 50000 Pa
the paper's vehicle (Lee 2012, section 3.3) under the U.S. Standard Atmosphere 1976" -- - <two.jsonl

percentiles='3*P1
3*P5
3*P10
3*P50
3*P90
3*P95
3*P99
constant q: mean
constant mass flow: mean
optimal program: mean
3*Apogee above the launch site (km)'
draws "dispersion summary: the density its percentiles imply, the percentiles marked" disp_summary.svg \
  "$percentiles
density implied by the percentiles
nominal optimum
3*Probability density (1/km)
drag coefficient ~ normal:0.9:0.05, dry mass ~ uniform:190:210" -- dispersion.json
draws "dispersion samples CSV: histograms, the samples' percentiles" disp_samples.svg \
  "$percentiles
3*Samples
percentiles P1, P5, P10, P50, P90, P95, P99 of the samples
400 samples" -- samples.csv
draws "dispersion summary with its JSON Lines samples" disp_both.svg \
  "$percentiles
3*Samples
nominal optimum
!of the samples
200 samples" -- dispersion2.json samples.jsonl

# The percentiles drawn from a samples file are the tool's own (type 7), mean and SD too.
if msg=$(PYTHONPATH=$root/scripts "$python" - samples.csv dispersion.json <<'PY' 2>&1
import math, sys
from apogee_plot.dispersion import statistics
from apogee_plot.read import read_output
samples, summary = (read_output(p) for p in sys.argv[1:])
for s, spread in zip(samples.items, summary.items):
    assert s.strategy == spread.strategy
    mine = statistics([a for a in s.apogee_m if math.isfinite(a)])
    for key, value in spread.apogee.items():
        if key in mine:
            assert math.isclose(mine[key], value, rel_tol=1e-12), (s.strategy, key, mine[key], value)
print("ok")
PY
); then ok "the samples' percentiles, mean and SD equal the summary's"; else bad "samples' statistics: $msg"; fi

# Every field the pictures read is one `apogee fields OUTPUT` lists (a CSV column or a JSON path),
# and every panel's column and percentile is among those read: a field renamed in the tool fails
# here, not as an empty panel.
for kind in optimize simulate simulate-summary curve dispersion dispersion-samples size; do
  "$apogee" fields "$kind" >"fields_$kind.md" || bad "apogee fields $kind"
done
if msg=$(PYTHONPATH=$root/scripts "$python" - <<'PY' 2>&1
import re
from apogee_plot import dispersion, fields, simulate
wrong = []
for kind, read in fields.READ.items():
    listed = set(re.findall(r"`([^`]+)`", "".join(
        "|".join(line.split("|")[1:3]) for line in open(f"fields_{kind}.md") if line.startswith("|"))))
    wrong += [f"{kind}: {name}" for name in read if name not in listed]
wrong += [f"simulate panel: {q.column}" for q in simulate.QUANTITIES.values()
          if q.column not in fields.SERIES + fields.PLANE_SERIES]
wrong += [f"dispersion: {key}" for key, _ in dispersion.PERCENTILES if key not in fields.STATISTICS]
print("not listed by apogee fields: " + ", ".join(wrong) if wrong else "ok")
PY
) && [ "$msg" = ok ]; then ok "every field read is listed by apogee fields"; else bad "fields: $msg"; fi

# Every line drawn lies inside its panel (the panels of a sweep of two leaves share the apogee
# axis: it must reach the highest line of all of them).
if msg=$(PYTHONPATH=$root/scripts "$python" - two.jsonl sim.csv <<'PY' 2>&1
import math, sys
from types import SimpleNamespace
from apogee_plot import optimize, simulate, style
from apogee_plot.read import read_output
style.apply_style()
out = []
for path, draw in zip(sys.argv[1:], (optimize.draw, simulate.draw)):
    fig = draw([read_output(path)], SimpleNamespace(title=None))
    for ax in fig.axes:
        lo, hi = ax.get_ylim()
        for line in ax.get_lines():
            ys = [y for y in line.get_ydata() if math.isfinite(y)]
            if line.get_transform() == ax.transData and ys and not lo <= min(ys) <= max(ys) <= hi:
                out.append(f"{path}: {ax.get_ylabel()}: {min(ys)}..{max(ys)} outside {lo}..{hi}")
print("; ".join(out) or "ok")
PY
) && [ "$msg" = ok ]; then ok "every line lies inside its panel"; else bad "clipped: $msg"; fi

# The scripts/plot command lines of docs/reference/figures.md run as written.
readme=$(awk '/Two pictures of its own, and the commands that made them/ {f = 1} f && /^```sh/ {g = 1; next} g && /^```/ {exit} g' "$root/docs/reference/figures.md")
mkdir -p readme/docs/figures
if [ -z "$readme" ]; then
  bad "docs/reference/figures.md: no scripts/plot command lines found"
elif (cd readme && cp -r "$root/configs" . && apogee() { "$apogee" "$@"; } &&
      eval "${readme//scripts\/plot/\"\$plot\"}") >readme.log 2>&1 &&
     [ -s readme/docs/figures/plot_simulate_m1670.png ] && [ -s readme/docs/figures/plot_optimize_sweep.png ]; then
  ok "the scripts/plot command lines of docs/reference/figures.md draw its two pictures"
else
  bad "README's command lines: $(cat readme.log)"
fi

draws "curve: the paper's Fig. 4 (constant mass flow, the approximate model dashed)" curve.svg \
  "Offset from the optimum φ (%)
Apogee above the launch site (km)
Constant mass flow: apogee against φ = (v_r − v_r,opt)/v_r,opt (Eq. 31)
optimum (Eq. 20b), φ = 0
approximate model (Eqs. 10-13)
1*constant mass flow, mass ratio = 4
1*constant mass flow, mass ratio = 6" -- curve.csv
draws "simulate --summary: burn and coast altitudes" summary.svg \
  "Altitude above the launch site (km)
burn: altitude at burnout
constant q, closed form, mass ratio = 6
apogee" -- summary.csv
draws "size: the sized value per strategy" size.svg \
  "Mass ratio, vehicle.mass_ratio (-)
reaches 40 km
constant mass flow" -- size.json

# PNG: by default FILE's name with .png, the same bytes twice (deterministic); checked below.
background "$plot" failed.json >/dev/null 2>&1
background "$plot" failed.json -o again.png >/dev/null 2>&1

# Bad input: exit 2, one line naming the file, no traceback, the existing picture untouched.
printf 'a,b\n1,2\n' >unknown.csv
printf '{"x": 1}\n' >nometa.json
printf '\x89PNG\x00\x01' >binary.dat
head -c 2500 sim.csv >truncated.csv
echo keep >kept.png
for input in missing.csv unknown.csv nometa.json binary.dat truncated.csv; do
  "$plot" "$input" -o kept.png >out 2>err
  rc=$?
  if [ $rc = 2 ] && grep -q "^plot: $input: " err && ! grep -q Traceback err && [ "$(cat kept.png)" = keep ]; then
    ok "$input: exit 2, named: $(head -c 120 err)"
  else
    bad "$input: exit $rc: $(cat err)"
  fi
done
"$plot" sim.csv -o picture.jpg >out 2>err
if [ $? = 2 ] && grep -q "write .png or .svg" err && ! [ -e picture.jpg ]; then ok "-o .jpg refused"; else bad "-o .jpg: $(cat err)"; fi
"$plot" sim.csv failed.json -o mixed.png >out 2>err
if [ $? = 2 ] && grep -q "outputs of one kind" err; then ok "outputs of two kinds refused"; else bad "two kinds: $(cat err)"; fi

# scripts/plot_figures.py's figures (drawn above): titled SVGs.
figures=(fig1_constant_q_burn fig2_constant_q_phi fig3_constant_mdot_burn fig4_constant_mdot_phi
         fig5_goddard_vs_simple fig6_us1976 fig7_dispersion)
titles=("Fig. 1 Constant q: burn at each case's optimum" "Fig. 2 Constant q" "Fig. 3 Constant mass flow"
        "Fig. 4 Constant mass flow" "Optimal thrust program against constant q"
        "Optimum apogee against mass ratio" "The paper's case at mass ratio r = 6")
draws "simulate from an inclined rail in wind: the angle of attack and the trajectory in the plane" \
  plane.svg "Altitude h (km)
Thrust T (kN)
7*Time t (s)
Angle of attack (deg)
Downrange x (km)
burnout
apogee" -- plane.csv
wait
if ls .plot-* figs/.plot-* >/dev/null 2>&1; then bad "a temporary picture was left behind"; else ok "no temporary file left"; fi
for i in "${!figures[@]}"; do
  name=${figures[$i]}
  if msg=$("$python" "$texts" "figs/$name.svg" "${titles[$i]}" 2>&1); then ok "$name.svg titled"; else bad "$name.svg: $msg"; fi
done
if msg=$("$python" "$texts" figs/fig7_dispersion.svg 2*P1 2*P5 2*P10 2*P50 2*P90 2*P95 2*P99 2>&1); then
  ok "fig7_dispersion marks the seven percentiles in both panels"
else
  bad "fig7_dispersion: $msg"
fi
if "$python" "$root/scripts/plot_figures.py" --apogee no-such-apogee --out none >log 2>&1; then
  bad "a missing apogee binary was accepted"
elif grep -q "no apogee binary" log && ! grep -q Traceback log; then
  ok "a missing apogee binary is reported"
else
  bad "a missing apogee binary: $(cat log)"
fi

# Every PNG written is a valid, non-blank picture.
if msg=$("$python" - failed.png figs/*.png readme/docs/figures/*.png <<'PY' 2>&1
import sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.image as mpimg
for path in sys.argv[1:]:
    with open(path, "rb") as f:
        head = f.read(8)
    if head != b"\x89PNG\r\n\x1a\n":
        sys.exit(f"{path}: not a PNG (magic bytes {head!r})")
    img = mpimg.imread(path)
    if img.ndim != 3 or img.shape[0] < 200 or img.shape[1] < 200:
        sys.exit(f"{path}: unexpected image shape {img.shape}")
    rgb = img[..., :3]
    coloured = float((rgb.max(axis=2) - rgb.min(axis=2) > 0.3).mean())  # the curves, not the axes
    if float(rgb.std()) < 0.05 or coloured < 0.002:
        sys.exit(f"{path}: looks blank (pixel std {rgb.std():.4f}, coloured fraction {coloured:.4f})")
print(f"{len(sys.argv) - 1} pictures")
PY
); then ok "PNGs valid and not blank: $msg"; else bad "PNG: $msg"; fi
[ "$(ls figs/*.png 2>/dev/null | wc -l)" = ${#figures[@]} ] && ok "plot_figures.py wrote ${#figures[@]} PNGs" ||
  bad "plot_figures.py wrote $(ls figs/*.png 2>/dev/null | wc -l) PNGs"
cmp -s failed.png again.png && ok "the same PNG bytes twice" || bad "a second run gives different PNG bytes"

passed=$(grep -c '^ok:' results)
failed=$(grep -c '^FAIL:' results)
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
