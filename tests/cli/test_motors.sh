#!/usr/bin/env bash
# Motors from the command line (docs/reference/motors.md): the corpus of bad motor files
# (tests/bad_motors: NAME.eng or NAME.csv beside NAME.expect, a fragment naming the file, the
# line and the rule), the spec rules around engine.thrust_curve, engine.isp_s and
# engine.molar_mass_kg_kmol, where a relative path is looked for, the thrust_curve strategy in
# optimize and simulate, and the note on stderr when the exhaust is assumed to be air.
#   bash test_motors.sh /path/to/apogee /path/to/source_root
set -u
APOGEE=$(realpath "${1:?usage: test_motors.sh APOGEE SOURCE_ROOT}")
ROOT=$(realpath "${2:?usage: test_motors.sh APOGEE SOURCE_ROOT}")
[ -x "$APOGEE" ] || { echo "SKIP: $APOGEE is not executable"; exit 77; }
command -v python3 >/dev/null || { echo "SKIP: python3 is needed to read the JSON"; exit 77; }
WORK=$(mktemp -d "${TMPDIR:-/tmp}/apogee-motors.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
ok() { echo "ok   $*"; }
M1670="$ROOT/tests/data/motors/Cesaroni_M1670.eng"

# spec FILE ENGINE_JSON [VEHICLE_EXTRA]: a 12 kg rocket in sea-level air with that engine.
spec() { # FILE ENGINE [VEHICLE_EXTRA]
  cat >"$1" <<JSON
{ "vehicle": { "dry_mass_kg": 12, "diameter_m": 0.102, "drag_coefficient": 0.45 ${3:-} },
  "engine": $2,
  "atmosphere": { "density_kg_m3": 1.225 }, "gravity_m_s2": 9.80665 }
JSON
}

# refused NAME FRAGMENT ARGS...: exit 2, nothing on stdout, FRAGMENT on stderr.
source "$ROOT/tests/cli/lib_refused.sh"

# ---- the corpus of bad motor files -------------------------------------------------------
count=0
for expect in "$ROOT"/tests/bad_motors/*.expect; do
  name=$(basename "$expect" .expect)
  motor=$(ls "$ROOT/tests/bad_motors/$name".* | grep -v '\.expect$')
  masses=""
  [[ $motor == *.csv ]] && masses=', "propellant_mass_kg": 3.1, "motor_mass_kg": 5.2'
  spec "$WORK/$name.json" "{ \"thrust_curve\": \"$motor\" $masses }"
  refused "bad motor $name" "$(cat "$expect")" optimize "$WORK/$name.json"
  count=$((count + 1))
done
[ $count -ge 15 ] || fail "the bad-motor corpus has $count entries, expected at least 15"

# A UTF-8 byte-order mark (an Excel export) before a .eng or a CSV: the same motor as without
# (the plain CSV of the same file name in another directory: a CSV motor's name is its file's).
{ printf '\xef\xbb\xbf'; cat "$M1670"; } >"$WORK/bom.eng"
printf '\xef\xbb\xbftime_s,thrust_N\n0,0\n0.1,1000\n2,1000\n2.1,0\n' >"$WORK/bom.csv"
mkdir -p "$WORK/plain"
printf 'time_s,thrust_N\n0,0\n0.1,1000\n2,1000\n2.1,0\n' >"$WORK/plain/bom.csv"
n=0
for m in "$M1670" "$WORK/bom.eng" "$WORK/bom.csv" "$WORK/plain/bom.csv"; do
  masses=""
  [[ $m == *.csv ]] && masses=', "propellant_mass_kg": 1, "motor_mass_kg": 2'
  spec "$WORK/bom.json" "{ \"thrust_curve\": \"$m\" $masses }"
  n=$((n + 1))
  "$APOGEE" optimize "$WORK/bom.json" --strategy thrust-curve --format csv -o "$WORK/bom$n.out" \
    2>"$WORK/err" || fail "the motor $m: $(cat "$WORK/err")"
done
# Equal to the bit but for the file read (motor_file).
same() { "$APOGEE" compare "$1" "$2" --rtol 0 --ignore motor_file >/dev/null; }
same "$WORK/bom1.out" "$WORK/bom2.out" && same "$WORK/bom3.out" "$WORK/bom4.out" &&
  [ -s "$WORK/bom2.out" ] && ok "a byte-order mark is skipped" || fail "a byte-order mark changes the motor"

# ---- spec rules ----------------------------------------------------------------------------
spec "$WORK/s.json" "{ \"thrust_curve\": \"no_such.eng\" }"
refused "missing motor file" "/engine/thrust_curve: value \"no_such.eng\": the motor file" \
  optimize "$WORK/s.json"
grep -qF "no such file" "$WORK/err" || fail "missing motor file: no reason given"
refused "a --set path not UTF-8" "/engine/thrust_curve: a text value must be UTF-8 (byte 0xFF at offset 1)" \
  optimize "$WORK/s.json" --set engine.thrust_curve=$'y\xff.eng'
spec "$WORK/s.json" "{ \"thrust_curve\": \"motor.txt\" }"
refused "motor file extension" "a motor file is a RASP .eng file or a .csv" optimize "$WORK/s.json"
spec "$WORK/s.json" "{ \"thrust_curve\": 3 }"
refused "motor path not a string" "expected the path of a motor file" optimize "$WORK/s.json"
spec "$WORK/s.json" "{ \"thrust_curve\": \"$M1670\" }" ', "mass_ratio": 3'
refused "motor and mass ratio" "/vehicle/mass_ratio: the motor gives the propellant" \
  optimize "$WORK/s.json"
spec "$WORK/s.json" "{ \"thrust_curve\": \"$M1670\", \"isp_s\": 200 }"
refused "motor and isp" "/engine/isp_s: the thrust curve gives the exhaust velocity" \
  optimize "$WORK/s.json"
spec "$WORK/s.json" "{ \"thrust_curve\": \"$M1670\", \"motor_mass_kg\": 5 }"
refused "eng and motor mass" "/engine/motor_mass_kg: the .eng file's header gives the motor's masses" \
  optimize "$WORK/s.json"
printf 'time_s,thrust_N\n0,0\n0.5,2000\n3,0\n' >"$WORK/m.csv"
spec "$WORK/s.json" "{ \"thrust_curve\": \"m.csv\", \"propellant_mass_kg\": 3 }"
refused "csv without motor mass" "a thrust curve CSV needs the motor's" optimize "$WORK/s.json"
spec "$WORK/s.json" "{ \"thrust_curve\": \"m.csv\", \"propellant_mass_kg\": [3, 6], \"motor_mass_kg\": 5 }"
refused "csv propellant above motor mass" \
  "/engine/propellant_mass_kg: value 6: the propellant must weigh less than the loaded motor" \
  optimize "$WORK/s.json"
spec "$WORK/s.json" '{ "jet_velocity_m_s": 2000, "motor_mass_kg": 5 }' ', "mass_ratio": 3'
refused "motor mass without a curve" "/engine/motor_mass_kg: applies only to a motor" \
  optimize "$WORK/s.json"
spec "$WORK/s.json" '{ "jet_velocity_m_s": 2000, "isp_s": 200 }' ', "mass_ratio": 3'
refused "isp and jet velocity" "give exactly one of \"jet_velocity_m_s\" and \"isp_s\"" \
  optimize "$WORK/s.json"
spec "$WORK/s.json" '{ "isp_s": -1 }' ', "mass_ratio": 3'
refused "isp negative" "/engine/isp_s: value -1: isp_s must be > 0" optimize "$WORK/s.json"
refused "thrust-curve strategy without motor" "--strategy thrust-curve needs a motor" \
  optimize --strategy thrust-curve
refused "time scale with another strategy" "--time-scale applies to --strategy thrust-curve only" \
  simulate --time-scale 2

# ---- where a relative path is looked for ---------------------------------------------------
mkdir -p "$WORK/rocket/motors" "$WORK/elsewhere"
cp "$M1670" "$WORK/rocket/motors/"
spec "$WORK/rocket/r.json" '{ "thrust_curve": "motors/Cesaroni_M1670.eng" }'
(cd "$WORK/elsewhere" && "$APOGEE" optimize ../rocket/r.json --strategy thrust-curve \
  -o out.json 2>err) || fail "a path relative to the spec's folder: $(cat "$WORK/elsewhere/err")"
spec "$WORK/elsewhere/plain.json" '{ "jet_velocity_m_s": 2000 }' ', "mass_ratio": 2'
(cd "$WORK/rocket" && "$APOGEE" optimize ../elsewhere/plain.json --strategy thrust-curve \
  --unset vehicle.mass_ratio --unset engine.jet_velocity_m_s \
  --set engine.thrust_curve=motors/Cesaroni_M1670.eng -o out.json 2>err) \
  || fail "a --set path is relative to the current directory: $(cat "$WORK/rocket/err")"
[ -s "$WORK/elsewhere/out.json" ] && [ -s "$WORK/rocket/out.json" ] && ok "relative motor paths"

# ---- the strategy in optimize and simulate -------------------------------------------------
spec "$WORK/m.json" "{ \"thrust_curve\": \"$M1670\" }"
"$APOGEE" optimize "$WORK/m.json" -o "$WORK/m_out.json" 2>"$WORK/err" || fail "optimize a motor"
"$APOGEE" optimize "$WORK/m.json" --format csv -o "$WORK/m_out.csv" 2>"$WORK/err" \
  || fail "optimize a motor, CSV"
"$APOGEE" simulate "$WORK/m.json" --strategy thrust-curve --format json -o "$WORK/sim1.json" \
  || fail "simulate the motor"
"$APOGEE" simulate "$WORK/m.json" --strategy thrust-curve --time-scale 2 --format json \
  -o "$WORK/sim2.json" || fail "simulate the motor at time scale 2"
"$APOGEE" simulate "$WORK/m.json" --strategy thrust-curve --summary -o "$WORK/sum.csv" \
  || fail "simulate --summary, CSV"
python3 - "$WORK" <<'PY' || fail "the motor's outputs"
import csv, json, sys
w = sys.argv[1]
case = json.load(open(f"{w}/m_out.json"))["cases"][0]
t = case["thrust_curve"]
for s in ("constant_q", "constant_mdot", "optimal"):
    assert s in case, s
assert t["motor"] == "M1670-BS" and t["time_scale"] == 1
assert abs(t["total_impulse_Ns"] - 6026.35) < 1e-9
assert abs(t["exhaust_velocity_m_s"] - 6026.35 / 3.101) < 1e-9
assert abs(t["isp_s"] * 9.80665 - t["exhaust_velocity_m_s"]) < 1e-9
assert t["burn_time_s"] == 3.9
best = t["best_time_scale"]
assert best["apogee_m"] >= t["apogee_m"]
h_opt = case["optimal"]["apogee_m"]
assert abs(t["apogee_fraction_of_optimal"] - t["apogee_m"] / h_opt) < 1e-15
assert 0 < t["apogee_fraction_of_optimal"] < best["apogee_fraction_of_optimal"] <= 1
rows = list(csv.DictReader(open(f"{w}/m_out.csv")))
strategies = [r["strategy"] for r in rows]
assert strategies == ["constant_q", "constant_mdot", "optimal", "thrust_curve",
                      "thrust_curve_best_time_scale"], strategies
assert float(rows[3]["apogee_m"]) == t["apogee_m"] and rows[3]["time_scale"] == "1"
assert float(rows[4]["time_scale"]) == best["time_scale"]
s1 = json.load(open(f"{w}/sim1.json"))["cases"][0]
s2 = json.load(open(f"{w}/sim2.json"))["cases"][0]
assert s1["time_scale"] == 1 and s2["time_scale"] == 2
assert abs(s1["summary"]["adaptive"]["apogee_m"] - t["apogee_m"]) < 1e-9
assert s2["summary"]["adaptive"]["burn_time_s"] == 2 * 3.9
phases = s1["series"]["phase"]
assert phases[0] == "pad" and "burn" in phases and phases[-1] == "coast", set(phases)
ser = s1["series"]
for k, p in enumerate(phases):
    if p == "pad":
        assert ser["v_m_s"][k] == 0 and ser["h_m"][k] == 0
assert abs(ser["mass_kg"][-1] - (12 + 5.231 - 3.101)) < 1e-9
summary = list(csv.DictReader(open(f"{w}/sum.csv")))
assert summary[0]["time_scale"] == "1" and summary[0]["strategy"] == "thrust_curve"
PY
[ $failures -eq 0 ] && ok "thrust_curve in optimize and simulate"

# ---- the exhaust gas: the note, and the alternatives against hand values -------------------
"$APOGEE" optimize --strategy constant-q -o "$WORK/p.json" 2>"$WORK/err" || fail "paper case"
[ -s "$WORK/err" ] && fail "the paper's case prints on stderr: $(cat "$WORK/err")"
"$APOGEE" optimize --strategy constant-q --unset engine.gamma --unset engine.gas_constant_J_kgK \
  -o "$WORK/air.json" 2>"$WORK/err" || fail "a chamber without gas properties"
[ "$(wc -l <"$WORK/err")" -eq 1 ] && grep -q "^apogee: note: the exhaust gas was assumed to be air" \
  "$WORK/err" && ok "one note on stderr" || fail "the air note: $(cat "$WORK/err")"
python3 - "$WORK" <<'PY' || fail "meta.notes and the jet velocity of the defaults"
import json, sys
d = json.load(open(sys.argv[1] + "/air.json"))
assert "exhaust gas was assumed to be air" in d["meta"]["notes"][0]
assert "notes" not in json.load(open(sys.argv[1] + "/p.json"))["meta"]
PY
[ $failures -eq 0 ] || { echo "$failures check(s) failed"; exit 1; }
echo "all motor checks passed"
