#!/usr/bin/env bash
# No message says "nan" (docs/reference/errors.md): a corpus of extreme specs (huge and tiny Isp,
# diameters, masses, Cd, limits, gravity, scale heights, nozzles, launch altitudes, an air
# given by its density alone) through optimize in JSON and CSV; neither stderr nor any string
# value of the JSON (errors, notes, warnings, reasons, meta) nor a CSV row may hold "nan" or
# "-nan" (nor fmt's "inf"): each says what went wrong instead. The exit code is one of the
# documented ones (0, 2, 3, 4).
#   bash test_no_nan.sh /path/to/apogee /path/to/source_root
set -u
APOGEE=$(realpath "${1:?usage: test_no_nan.sh APOGEE SOURCE_ROOT}")
ROOT=$(realpath "${2:?usage: test_no_nan.sh APOGEE SOURCE_ROOT}")
[ -x "$APOGEE" ] || { echo "SKIP: $APOGEE is not executable"; exit 77; }
command -v python3 >/dev/null || { echo "SKIP: python3 is needed to read the JSON"; exit 77; }
WORK=$(mktemp -d "${TMPDIR:-/tmp}/apogee-nonan.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

US="$ROOT/configs/us1976.json"
ISP=(--unset engine.chamber_temperature_K --unset engine.chamber_pressure_atm --unset engine.gamma
     --unset engine.gas_constant_J_kgK)
# One case a line: the spec ("-" for the embedded paper spec) and the options.
corpus() {
  cat <<EOF
- --set vehicle.mass_ratio=4 --set engine.isp_s=1e300 ${ISP[*]}
- --set vehicle.mass_ratio=4 --set engine.isp_s=1e200 ${ISP[*]}
- --set vehicle.mass_ratio=4 --set engine.isp_s=1e-300 ${ISP[*]}
- --set vehicle.mass_ratio=4 --set vehicle.diameter_m=98
- --set vehicle.mass_ratio=4 --set vehicle.diameter_m=1e-300
- --set vehicle.mass_ratio=4 --set vehicle.diameter_m=1e300
- --set vehicle.mass_ratio=4 --set vehicle.dry_mass_kg=1e-300
- --set vehicle.mass_ratio=4 --set vehicle.dry_mass_kg=1e300
- --set vehicle.mass_ratio=1.0000001
- --set vehicle.mass_ratio=1e300
- --set vehicle.mass_ratio=4 --set vehicle.drag_coefficient=0
- --set vehicle.mass_ratio=4 --set vehicle.drag_coefficient=1e300
- --set vehicle.mass_ratio=4 --set vehicle.max_acceleration_g=1.0000001
- --set vehicle.mass_ratio=4 --set engine.max_thrust_to_weight=1.0000001
- --set vehicle.mass_ratio=4 --set vehicle.max_dynamic_pressure_Pa=1e-300
- --set vehicle.mass_ratio=4 --set atmosphere.model=exponential --set atmosphere.scale_height_m=1e-300
- --set vehicle.mass_ratio=4 --set engine.exit_pressure_atm=1e-12
- --set vehicle.mass_ratio=4 --set engine.chamber_temperature_K=1e300
- --set vehicle.mass_ratio=4 --set engine.chamber_temperature_K=1e-300
- --set vehicle.mass_ratio=4 --set gravity_m_s2=1e-300
- --set vehicle.mass_ratio=4 --set gravity_m_s2=1e300
$US --set vehicle.mass_ratio=4 --set vehicle.diameter_m=98
$US --set vehicle.mass_ratio=4 --set vehicle.drag_coefficient=0
$US --set vehicle.mass_ratio=4 --set vehicle.drag_coefficient=1e-20
$US --set vehicle.mass_ratio=4 --set engine.exit_pressure_atm=1e-12
$US --set vehicle.mass_ratio=4 --set gravity.surface_m_s2=1e-300
$US --set vehicle.mass_ratio=4 --set gravity.radius_m=1e-300
$US --set vehicle.mass_ratio=4 --set atmosphere.launch_altitude_m=999999
$US --set vehicle.mass_ratio=4 --set engine.chamber_temperature_K=1e300
$US --set vehicle.mass_ratio=4 --set vehicle.max_dynamic_pressure_Pa=1e-300
$US --set vehicle.mass_ratio=1e300
$US --set vehicle.mass_ratio=8 --set engine.isp_s=1e5 ${ISP[*]}
$ROOT/configs/goddard_cops.json
EOF
}
n=0
while read -r spec args; do
  n=$((n + 1))
  [ "$spec" = "-" ] && spec=""
  # shellcheck disable=SC2086  # the options split into words on purpose
  for format in json csv; do
    timeout 300 "$APOGEE" optimize $spec $args --format "$format" -o "$WORK/out.$n.$format" \
      2>"$WORK/err.$n.$format" </dev/null
    rc=$?
    case $rc in 0 | 2 | 3 | 4) ;; *) fail "case $n ($spec $args, $format): exit $rc" ;; esac
    if grep -qiE '(^|[^a-z])-?(nan|inf)([^a-z]|$)' "$WORK/err.$n.$format"; then
      fail "case $n ($spec $args, $format): stderr says $(grep -oiE '.{60}(nan|inf).{20}' "$WORK/err.$n.$format" | head -1)"
    fi
  done
  echo "$n $spec $args" >>"$WORK/cases"
done < <(corpus)
python3 - "$WORK" "$n" <<'PY' || fail "a string of the outputs says nan"
import json, os, re, sys
work, n = sys.argv[1], int(sys.argv[2])
bad = re.compile(r"(?<![a-z])-?(nan|inf)(?![a-z])", re.I)
found = []
def walk(x, at, where):
    if isinstance(x, dict):
        for k, v in x.items():
            walk(v, f"{at}/{k}", where)
    elif isinstance(x, list):
        for i, v in enumerate(x):
            walk(v, f"{at}/{i}", where)
    elif isinstance(x, str) and bad.search(x):
        found.append(f"case {where}: {at}: {x[:200]}")
for k in range(1, n + 1):
    path = f"{work}/out.{k}.json"
    if os.path.exists(path) and os.path.getsize(path):
        walk(json.load(open(path)), "", k)
    path = f"{work}/out.{k}.csv"
    if os.path.exists(path):
        for line in open(path):
            # numbers never print nan in CSV (empty fields); the text fields must not either
            if bad.search(line):
                found.append(f"case {k}: CSV: {line[:200]}")
for f in found[:20]:
    print(f)
print(f"{n} specs, {len(found)} strings with nan")
sys.exit(1 if found else 0)
PY
[ "$failures" -eq 0 ] && echo "PASS" || { echo "$failures failure(s)"; exit 1; }
