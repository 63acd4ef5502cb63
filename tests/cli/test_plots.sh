#!/usr/bin/env bash
# scripts/plot_figures.py draws every figure as a valid, non-blank PNG (a small case: mass ratios
# 4 and 6, a coarse phi grid). Skipped (exit 77) when Debian's Python has no matplotlib.
#   bash test_plots.sh /path/to/apogee /path/to/source_root
set -uo pipefail
apogee=${1:?usage: test_plots.sh APOGEE SOURCE_ROOT}
root=${2:?usage: test_plots.sh APOGEE SOURCE_ROOT}
python=/usr/bin/python3

if ! [ -x "$python" ] || ! "$python" -c 'import matplotlib' >/dev/null 2>&1; then
  echo "SKIP: matplotlib not installed (scripts/setup --with-plots installs it)"
  exit 77
fi

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0
failed=0
ok() { passed=$((passed + 1)); echo "ok: $*"; }
bad() { failed=$((failed + 1)); echo "FAIL: $*"; }

figures=(fig1_constant_q_burn fig2_constant_q_phi fig3_constant_mdot_burn fig4_constant_mdot_phi
         fig5_goddard_vs_simple fig6_us1976 fig7_dispersion)

if "$python" "$root/scripts/plot_figures.py" --apogee "$apogee" --out "$tmp/out" --svg \
     --set vehicle.mass_ratio=4,6 --phi=-30:30:5 >"$tmp/log" 2>&1; then
  ok "plot_figures.py exits 0"
else
  bad "plot_figures.py failed:"; cat "$tmp/log"
fi

for name in "${figures[@]}"; do
  png=$tmp/out/$name.png
  if msg=$("$python" - "$png" <<'PY' 2>&1
import sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.image as mpimg
path = sys.argv[1]
with open(path, "rb") as f:
    head = f.read(8)
if head != b"\x89PNG\r\n\x1a\n":
    sys.exit(f"{path}: not a PNG (magic bytes {head!r})")
img = mpimg.imread(path)
if img.ndim != 3 or img.shape[0] < 200 or img.shape[1] < 200:
    sys.exit(f"{path}: unexpected image shape {img.shape}")
rgb = img[..., :3]
std = float(rgb.std())
inked = float((rgb.mean(axis=2) < 0.5).mean())
coloured = float((rgb.max(axis=2) - rgb.min(axis=2) > 0.3).mean())  # the curves, not the axes
if std < 0.05 or inked < 0.005:
    sys.exit(f"{path}: looks blank (pixel std {std:.4f}, dark fraction {inked:.4f})")
if coloured < 0.002:
    sys.exit(f"{path}: axes but no curves (coloured fraction {coloured:.4f})")
print(f"{img.shape[1]}x{img.shape[0]}, pixel std {std:.3f}, coloured fraction {coloured:.3f}")
PY
  ); then
    ok "$name.png valid and not blank ($msg)"
  else
    bad "$name.png: $msg"
  fi
  svg=$tmp/out/$name.svg
  if [ -s "$svg" ] && grep -q '<svg' "$svg"; then ok "$name.svg written"; else bad "$name.svg missing"; fi
done

# The dispersion's histograms mark the seven percentiles of the summary (matplotlib's SVG keeps
# each label's text in a comment beside its glyphs): both panels, each label once per panel.
svg=$tmp/out/fig7_dispersion.svg
for p in P1 P5 P10 P50 P90 P95 P99; do
  n=$(grep -c -- "<!-- $p -->" "$svg" 2>/dev/null || true)
  if [ "$n" = 2 ]; then ok "fig7_dispersion marks $p in both panels"; else bad "fig7_dispersion: $p marked ${n:-0} times (expected 2)"; fi
done

# The same run twice gives the same bytes (fixed style, no dates in the metadata).
if "$python" "$root/scripts/plot_figures.py" --apogee "$apogee" --out "$tmp/again" \
     --set vehicle.mass_ratio=4,6 --phi=-30:30:5 --only fig2_constant_q_phi >/dev/null 2>&1 &&
   cmp -s "$tmp/out/fig2_constant_q_phi.png" "$tmp/again/fig2_constant_q_phi.png"; then
  ok "output is deterministic"
else
  bad "a second run gives different bytes for fig2_constant_q_phi.png"
fi

# Any spec's output draws: the burn and optimal-program figures on U.S. 1976 air, whose series
# have only the common columns (no closed-form or approximate extras).
if "$python" "$root/scripts/plot_figures.py" --apogee "$apogee" --out "$tmp/us1976" \
     --spec "$root/configs/us1976.json" --set vehicle.mass_ratio=4 --only fig1_constant_q_burn \
     --only fig3_constant_mdot_burn --only fig5_goddard_vs_simple >"$tmp/log" 2>&1 &&
   [ -s "$tmp/us1976/fig1_constant_q_burn.png" ] && [ -s "$tmp/us1976/fig3_constant_mdot_burn.png" ] &&
   [ -s "$tmp/us1976/fig5_goddard_vs_simple.png" ]; then
  ok "figures 1, 3 and 5 draw from a U.S. 1976 spec"
else
  bad "figures from a U.S. 1976 spec:"; cat "$tmp/log"
fi

# A missing binary is a clear error, not a traceback.
if "$python" "$root/scripts/plot_figures.py" --apogee "$tmp/no-such-apogee" --out "$tmp/none" \
     >"$tmp/log" 2>&1; then
  bad "a missing apogee binary was accepted"
elif grep -q "no apogee binary" "$tmp/log" && ! grep -q Traceback "$tmp/log"; then
  ok "a missing apogee binary is reported"
else
  bad "a missing apogee binary: unexpected message:"; cat "$tmp/log"
fi

# scripts/plot_output.py draws any output: apogee against one and two swept parameters (U.S.
# 1976 air, the optimal program from the conditions among the strategies), and a simulate series.
"$apogee" optimize "$root/configs/us1976.json" --set vehicle.mass_ratio=2:8:2 --quiet \
  -o "$tmp/one.json" || bad "optimize for plot_output (one swept parameter)"
"$apogee" optimize "$root/configs/us1976.json" --set vehicle.mass_ratio=2:8:3 \
  --set vehicle.diameter_m=0.2,0.4 --strategy constant-mdot,optimal --format jsonl --quiet \
  -o "$tmp/two.jsonl" || bad "optimize for plot_output (two swept parameters)"
"$apogee" simulate "$root/configs/us1976.json" --strategy optimal --set vehicle.mass_ratio=4,6 \
  --format json -o "$tmp/sim.json" || bad "simulate for plot_output"
for input in one.json two.jsonl sim.json; do
  if "$python" "$root/scripts/plot_output.py" "$tmp/$input" -o "$tmp/$input.png" >"$tmp/log" 2>&1 &&
     "$python" - "$tmp/$input.png" <<'PY' >>"$tmp/log" 2>&1
import sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.image as mpimg
img = mpimg.imread(sys.argv[1])[..., :3]
coloured = float((img.max(axis=2) - img.min(axis=2) > 0.3).mean())
assert img.shape[0] >= 200 and img.std() > 0.05 and coloured > 0.002, (img.shape, coloured)
PY
  then
    ok "plot_output.py draws $input"
  else
    bad "plot_output.py on $input:"; cat "$tmp/log"
  fi
done

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
