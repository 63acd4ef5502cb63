#!/usr/bin/env bash
# A catalogue of motors is a sweep (docs/reference/motors.md): engine.thrust_curve as a list of
# public RASP files (tests/data/motors), by --set a.eng,b.eng and in a spec file (relative to
# its folder), swept after the numeric leaves; every case equals the run of its motor alone
# (every strategy, to the bit), its parameters and the CSV name the motor's file and the
# motor_file and motor columns its file and name; --format table shows which motor, how high,
# how hard; a bad list is refused naming its element (exit 2).
#   bash test_motor_catalogue.sh /path/to/apogee /path/to/source_root
set -u
APOGEE=$(realpath "${1:?usage: test_motor_catalogue.sh APOGEE SOURCE_ROOT}")
ROOT=$(realpath "${2:?usage: test_motor_catalogue.sh APOGEE SOURCE_ROOT}")
[ -x "$APOGEE" ] || { echo "SKIP: $APOGEE is not executable"; exit 77; }
command -v python3 >/dev/null || { echo "SKIP: python3 is needed to read the JSON"; exit 77; }
WORK=$(mktemp -d "${TMPDIR:-/tmp}/apogee-catalogue.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
ok() { echo "ok   $*"; }

mkdir -p "$WORK/rocket/motors" "$WORK/elsewhere"
cp "$ROOT"/tests/data/motors/*.eng "$WORK/rocket/motors/"
MOTORS=(Cesaroni_J360 Cesaroni_M1300 Cesaroni_M1540 Cesaroni_M1670)
# configs/motor_m1670.json's rocket (U.S. 1976 air from 1400 m, inverse-square gravity).
spec() { # FILE CURVE_JSON
  cat >"$1" <<JSON
{ "vehicle": { "dry_mass_kg": [5, 7], "diameter_m": 0.102, "drag_coefficient": 0.5 },
  "engine": { "thrust_curve": $2 },
  "atmosphere": { "model": "us1976", "launch_altitude_m": 1400 },
  "gravity": { "model": "inverse_square" } }
JSON
}
list=""
for m in "${MOTORS[@]}"; do list+="${list:+, }\"motors/$m.eng\""; done
spec "$WORK/rocket/catalogue.json" "[$list]"
# Run from elsewhere: the list's paths are relative to the spec's folder.
(cd "$WORK/elsewhere" && "$APOGEE" optimize ../rocket/catalogue.json --quiet -o "$WORK/all.json" \
  2>"$WORK/err" && "$APOGEE" optimize ../rocket/catalogue.json --quiet --format csv \
  -o "$WORK/all.csv" 2>"$WORK/err") || fail "optimize the catalogue: $(cat "$WORK/err")"
# Each motor alone, the same dry masses.
for m in "${MOTORS[@]}"; do
  spec "$WORK/rocket/$m.json" "\"motors/$m.eng\""
  (cd "$WORK/elsewhere" && "$APOGEE" optimize "../rocket/$m.json" --quiet -o "$WORK/$m.json" \
    2>"$WORK/err") || fail "optimize $m alone: $(cat "$WORK/err")"
done
python3 - "$WORK" "${MOTORS[@]}" <<'PY' || fail "the catalogue against each motor alone"
import csv, json, sys
w, motors = sys.argv[1], sys.argv[2:]
d = json.load(open(f"{w}/all.json"))
meta = d["meta"]
assert meta["swept"] == ["vehicle.dry_mass_kg", "engine.thrust_curve"], meta["swept"]
assert meta["case_count"] == 8 and len(d["cases"]) == 8
assert "each case" in meta["models"]["thrust"], meta["models"]["thrust"]
assert meta["resolved_spec"]["engine"]["thrust_curve"] == [f"motors/{m}.eng" for m in motors]
rows = list(csv.DictReader(open(f"{w}/all.csv")))
names = set()
for c in d["cases"]:
    i = c["case"]
    motor, dry = motors[i % 4], [5, 7][i // 4]  # the motor varies fastest
    assert c["parameters"] == {"vehicle.dry_mass_kg": dry, "engine.thrust_curve": f"motors/{motor}.eng"}, c["parameters"]
    alone = json.load(open(f"{w}/{motor}.json"))["cases"][dry == 7]
    strip = lambda x: {k: v for k, v in x.items() if k not in ("case", "parameters")}
    # Every strategy and the derived values, to the bit.
    assert json.dumps(strip(c)) == json.dumps(strip(alone)), (i, motor)
    t = c["thrust_curve"]
    assert t["motor_file"] == f"../rocket/motors/{motor}.eng", t["motor_file"]
    assert t["best_time_scale"]["motor"] == t["motor"] and t["best_time_scale"]["motor_file"] == t["motor_file"]
    names.add(t["motor"])
    # The CSV's rows of the case: the swept file, the name and the file on both motor rows.
    mine = [r for r in rows if r["case"] == str(i)]
    assert [r["strategy"] for r in mine] == ["constant_q", "constant_mdot", "optimal",
                                             "thrust_curve", "thrust_curve_best_time_scale"]
    for r in mine:
        assert r["engine.thrust_curve"] == f"motors/{motor}.eng" and r["vehicle.dry_mass_kg"] == str(dry)
        motor_row = r["strategy"].startswith("thrust_curve")
        assert (r["motor"], r["motor_file"]) == ((t["motor"], t["motor_file"]) if motor_row else ("", ""))
    assert float(mine[3]["apogee_m"]) == t["apogee_m"]
    assert float(mine[4]["apogee_m"]) == t["best_time_scale"]["apogee_m"]
assert names == {"J360SM", "M1300-IM", "M1540-IM", "M1670-BS"}, names
print("ok: 8 cases, each its motor alone to the bit; parameters and CSV name the motor")
PY
[ $failures -eq 0 ] && ok "the catalogue: each case is its motor alone"

# --set a.eng,b.eng (relative to the current directory), and the table people read.
(cd "$WORK/rocket" && "$APOGEE" optimize "$WORK/rocket/Cesaroni_M1670.json" --quiet \
  --strategy thrust-curve --set vehicle.dry_mass_kg=5 \
  --set engine.thrust_curve=motors/Cesaroni_M1300.eng,motors/Cesaroni_M1670.eng \
  --format table -o "$WORK/table.txt" 2>"$WORK/err") || fail "--set a list: $(cat "$WORK/err")"
python3 - "$WORK" <<'PY' || fail "the catalogue's table"
import json, sys
w = sys.argv[1]
lines = open(f"{w}/table.txt").read().splitlines()
head = lines[0].split()
assert head[:3] == ["case", "engine.thrust_curve", "strategy"], head
body = [l for l in lines[1:] if l.strip()]
assert len(body) == 4, body  # two motors, as they are and at their best time scale
for motor, name, k in (("M1300-IM", "Cesaroni_M1300", 0), ("M1670-BS", "Cesaroni_M1670", 2)):
    assert f"motors/{name}.eng" in body[k] and motor in body[k], body
    assert f"{motor}, best time scale" in body[k + 1], body
    alone = json.load(open(f"{w}/{name}.json"))["cases"][0]["thrust_curve"]
    assert f"{alone['apogee_m']:.0f}" in body[k].split(), (body[k], alone["apogee_m"])
print("ok: the table names each motor and its apogee")
PY
[ $failures -eq 0 ] && ok "--set a list of motors, --format table"

# refused NAME FRAGMENT ARGS...: exit 2, nothing on stdout, FRAGMENT on stderr.
source "$ROOT/tests/cli/lib_refused.sh"
cat_spec="$WORK/rocket/catalogue.json"
refused "a missing motor of the list" "/engine/thrust_curve/1: value \"nope.eng\": the motor file" \
  optimize "$cat_spec" --set "engine.thrust_curve=$WORK/rocket/motors/Cesaroni_J360.eng,nope.eng"
refused "a mixed list" "all .eng files or all .csv files" \
  optimize "$cat_spec" --set "engine.thrust_curve=$WORK/rocket/motors/Cesaroni_J360.eng,m.csv"
refused "an empty list" "a list of motors must not be empty" \
  optimize "$cat_spec" --set 'engine.thrust_curve=[]'
printf 'M1X 75 757 0 3 2 CTI\n0 0\n1 100\n' >"$WORK/rocket/motors/bad.eng"
refused "a bad file of the list" "motors/bad.eng:1: the total mass (2 kg) must exceed" \
  optimize "$cat_spec" --set "engine.thrust_curve=$WORK/rocket/motors/Cesaroni_J360.eng,$WORK/rocket/motors/bad.eng"
refused "one case asked of a catalogue" "the spec sweeps vehicle.dry_mass_kg" \
  size "$cat_spec" --target-apogee-m 3000
refused "one motor asked of a catalogue" "the spec sweeps engine.thrust_curve" \
  size "$cat_spec" --set vehicle.dry_mass_kg=5 --target-apogee-m 3000

[ $failures -eq 0 ] || { echo "$failures check(s) failed"; exit 1; }
echo "PASS: motor catalogues"
