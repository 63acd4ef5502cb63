#!/usr/bin/env bash
# Dispersion and sizing from the command line (docs/reference/dispersion.md): the same bytes
# for any --threads, shards whose samples concatenate to the whole run's, failed samples counted
# (exit 4), bad distributions and unreachable targets (exit 2 and 3, with their messages).
#   bash test_dispersion.sh /path/to/apogee /path/to/source_root
set -u
APOGEE=$(realpath "${1:?usage: test_dispersion.sh APOGEE SOURCE_ROOT}")
ROOT=$(realpath "${2:?usage: test_dispersion.sh APOGEE SOURCE_ROOT}")
[ -x "$APOGEE" ] || { echo "SKIP: $APOGEE is not executable"; exit 77; }
command -v python3 >/dev/null || { echo "SKIP: python3 is needed to read the JSON"; exit 77; }
WORK=$(mktemp -d "${TMPDIR:-/tmp}/apogee-dispersion.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
expect() {  # expect CODE TEXT -- command...: the exit code and a piece of stderr
  local code=$1 text=$2
  shift 3
  "$@" >"$WORK/out" 2>"$WORK/err"
  local got=$?
  [ "$got" -eq "$code" ] || fail "exit $got (expected $code): $*: $(cat "$WORK/err")"
  grep -qF -- "$text" "$WORK/err" || fail "stderr lacks '$text': $*: $(cat "$WORK/err")"
}

run=("$APOGEE" dispersion --set vehicle.mass_ratio=6 --vary vehicle.drag_coefficient=normal:0.9:0.05
     --vary vehicle.dry_mass_kg=uniform:190:210 --samples 300 --seed 3)
"${run[@]}" --threads 1 -o "$WORK/t1.json" --samples-out "$WORK/t1.csv" || fail "1 thread"
"${run[@]}" --threads 2 -o "$WORK/t2.json" --samples-out "$WORK/t2.csv" || fail "2 threads"
cmp -s "$WORK/t1.json" "$WORK/t2.json" || fail "the summary differs between 1 and 2 threads"
cmp -s "$WORK/t1.csv" "$WORK/t2.csv" || fail "the samples differ between 1 and 2 threads"
for k in 1 2 3; do
  "${run[@]}" --shard "$k/3" --samples-out "$WORK/s$k.csv" -o /dev/null || fail "shard $k/3"
  "${run[@]}" --shard "$k/3" --samples-out "$WORK/s$k.jsonl" -o /dev/null || fail "shard $k/3 jsonl"
done
"${run[@]}" --samples-out "$WORK/all.jsonl" -o /dev/null || fail "the whole run, JSONL"
cat "$WORK/s1.csv" "$WORK/s2.csv" "$WORK/s3.csv" | cmp -s - "$WORK/t1.csv" ||
  fail "the shards' CSV samples do not concatenate to the whole run's"
cat "$WORK/s1.jsonl" "$WORK/s2.jsonl" "$WORK/s3.jsonl" | cmp -s - "$WORK/all.jsonl" ||
  fail "the shards' JSONL samples do not concatenate to the whole run's"
"${run[@]}" --format csv -o "$WORK/summary.csv" || fail "the CSV summary"
python3 - "$WORK" <<'PY' || fail "the dispersion's outputs"
import csv, json, statistics, sys
w = sys.argv[1]
d = json.load(open(f"{w}/t1.json"))
assert d["meta"]["schema"] == "apogee.dispersion" and d["meta"]["samples"] == 300
assert [v["path"] for v in d["meta"]["vary"]] == ["vehicle.drag_coefficient", "vehicle.dry_mass_kg"]
rows = list(csv.DictReader(open(f"{w}/t1.csv")))
assert len(rows) == 300 and [int(r["sample"]) for r in rows] == list(range(300))
for s in d["strategies"]:
    name = s["strategy"]
    apogees = [float(r[f"{name}_apogee_m"]) for r in rows]
    # The summary is the statistics of the samples file (to the digits both print).
    assert abs(s["apogee_m"]["mean"] - statistics.fmean(apogees)) < 1e-9 * s["apogee_m"]["mean"]
    assert abs(s["apogee_m"]["sd"] - statistics.stdev(apogees)) < 1e-9 * s["apogee_m"]["sd"]
    assert s["apogee_m"]["p1"] <= s["apogee_m"]["p50"] <= s["apogee_m"]["p99"]
    assert s["failed"] == 0 and s["first_failure"] is None
    assert s["max_dynamic_pressure_Pa"]["count"] == 300
table = list(csv.DictReader(open(f"{w}/summary.csv")))
assert {(r["strategy"], r["quantity"]) for r in table} >= {("constant_q", "apogee_m"), ("constant_mdot", "apogee_m")}
PY
# The robust burn: the same bytes for any --threads; its percentile at least the nominal
# decision's, its nominal cost at least 0.
robust=("$APOGEE" dispersion --set vehicle.mass_ratio=6 --vary vehicle.drag_coefficient=normal:0.9:0.05
        --samples 200 --seed 5 --robust 10 --strategy constant-q,constant-mdot)
"${robust[@]}" --threads 1 -o "$WORK/r1.json" || fail "robust, 1 thread"
"${robust[@]}" --threads 2 -o "$WORK/r2.json" || fail "robust, 2 threads"
cmp -s "$WORK/r1.json" "$WORK/r2.json" || fail "the robust burn differs between 1 and 2 threads"
python3 -c "
import json, sys
for s in json.load(open(sys.argv[1]))['strategies']:
    b = s['robust']
    assert b['percentile'] == 10 and b['percentile_apogee_m'] >= b['nominal_decision_percentile_apogee_m'] - 1e-9, b
    assert b['nominal_decision_percentile_apogee_m'] == s['apogee_m']['p10'], (b, s['apogee_m'])
    assert b['nominal_apogee_cost_m'] >= -1e-6 and b['nominal_apogee_m'] <= s['nominal_apogee_m'] + 1e-6, b" \
  "$WORK/r1.json" || fail "the robust burn's output"
# The spec's "dispersion" section gives the same run as --vary; a --vary replaces its leaf.
"$APOGEE" dispersion "$ROOT/configs/paper_tolerances.json" --samples 300 --seed 3 \
  -o "$WORK/spec.json" || fail "the spec's dispersion section"
"$APOGEE" dispersion "$ROOT/configs/paper_tolerances.json" --samples 300 --seed 3 \
  --vary vehicle.drag_coefficient=normal:0.9:0.2 -o "$WORK/spec_vary.json" || fail "--vary over the spec"
python3 - "$WORK" <<'PY' || fail "the spec's dispersion section against --vary"
import json, sys
w = sys.argv[1]
spec, flags, wider = (json.load(open(f"{w}/{n}.json")) for n in ("spec", "t1", "spec_vary"))
assert spec["strategies"] == flags["strategies"]
assert [v["distribution"] for v in wider["meta"]["vary"]] == ["normal:0.9:0.2", "uniform:190:210"]
assert wider["strategies"][0]["apogee_m"]["sd"] > 2 * spec["strategies"][0]["apogee_m"]["sd"]
PY
# Failed samples (a normal Cd with a wide spread draws negative ones): counted, exit 4.
expect 4 "samples failed (first: sample" -- "$APOGEE" dispersion --set vehicle.mass_ratio=6 \
  --vary vehicle.drag_coefficient=normal:0.9:0.6 --samples 100 -o "$WORK/wide.json"
python3 -c "
import json, sys; s = json.load(open(sys.argv[1]))['strategies'][0]
assert 0 < s['failed'] < 30 and 'drag_coefficient must be >= 0' in s['first_failure'], s
assert s['apogee_m']['count'] == 100 - s['failed']" "$WORK/wide.json" || fail "the failed samples' counts"
# Bad input: exit 2 with the rule; nothing written.
expect 2 "--vary vehicle.drag_coefficient: distribution 'normal:0.9': normal takes 2 numbers" -- \
  "$APOGEE" dispersion --set vehicle.mass_ratio=6 --vary vehicle.dry_mass_kg=uniform:190:210 \
  --vary vehicle.drag_coefficient=normal:0.9 -o "$WORK/bad.json"
[ ! -e "$WORK/bad.json" ] || fail "a refused run wrote its output"
expect 2 "SD must be > 0" -- "$APOGEE" dispersion --set vehicle.mass_ratio=6 \
  --vary vehicle.drag_coefficient=normal:0.9:0
expect 2 "LO < HI fails" -- "$APOGEE" dispersion --set vehicle.mass_ratio=6 \
  --vary vehicle.drag_coefficient=uniform:1:0.5
expect 2 "unknown kind 'gauss'" -- "$APOGEE" dispersion --set vehicle.mass_ratio=6 \
  --vary vehicle.drag_coefficient=gauss:1:0.5
expect 2 "unknown numeric leaf \"vehicle.drag_coeff\"; did you mean \"vehicle.drag_coefficient\"" -- "$APOGEE" dispersion --set vehicle.mass_ratio=6 \
  --vary vehicle.drag_coeff=normal:0.9:0.1
expect 2 "the spec sweeps vehicle.mass_ratio" -- "$APOGEE" dispersion \
  --vary vehicle.drag_coefficient=normal:0.9:0.1
expect 2 "drag_coefficient must be >= 0" -- "$APOGEE" dispersion --set vehicle.mass_ratio=6 \
  --vary vehicle.drag_coefficient=normal:-1:0.1

# Sizing: the three strategies reach the target.
"$APOGEE" size --set vehicle.mass_ratio=6 --target-apogee-m 40000 --solve-for vehicle.mass_ratio \
  -o "$WORK/size.json" || fail "size"
python3 -c "
import json, sys; d = json.load(open(sys.argv[1]))
assert d['meta']['schema'] == 'apogee.size' and d['solve_for'] == 'vehicle.mass_ratio'
assert [s['strategy'] for s in d['strategies']] == ['constant_q', 'constant_mdot', 'optimal']
for s in d['strategies']:
    assert abs(s['apogee_m'] - 40000) < 1e-6 * 40000 and s['apogee_grows_with_value'], s
# The optimal program needs the least, constant flow the most (the paper's ranking).
v = [s['value'] for s in d['strategies']]
assert v[2] < v[0] < v[1], v" "$WORK/size.json" || fail "the sizing's output"
# An unreachable target: that strategy fails in its place (exit 4), naming the apogee at the
# bound; the others are sized as usual.
expect 4 "constant-q has no value: the target apogee 1e+09 m is out of reach with vehicle.mass_ratio" \
  -- "$APOGEE" size --set vehicle.mass_ratio=6 --target-apogee-m 1e9 --solve-for vehicle.mass_ratio
# The spec's value on the upper bound: the same root. A target exceeded over the whole range
# has no value that flies to it: the strategy fails (the bound would fly higher).
"$APOGEE" size --set vehicle.mass_ratio=6 --target-apogee-m 40000 --solve-for vehicle.mass_ratio \
  --bounds 1.5:6 --strategy constant-q --format csv -o "$WORK/size_hi.csv" || fail "size, on the bound"
expect 4 "exceeded over the whole range with vehicle.diameter_m in [0.1, 0.3]" -- "$APOGEE" size \
  --set vehicle.mass_ratio=6 --target-apogee-m 40000 --solve-for vehicle.diameter_m \
  --bounds 0.1:0.3 --strategy constant-q --format csv -o "$WORK/size_reached.csv"
python3 - "$WORK" <<'PY' || fail "the sizing on a bound"
import csv, json, sys
w = sys.argv[1]
inside = json.load(open(f"{w}/size.json"))["strategies"][0]
[hi] = csv.DictReader(open(f"{w}/size_hi.csv"))
assert abs(float(hi["value"]) - inside["value"]) < 1e-9 * inside["value"] and hi["status"] == "ok", hi
[reached] = csv.DictReader(open(f"{w}/size_reached.csv"))
assert reached["status"] == "failed" and reached["value"] == "" and reached["apogee_m"] == "", reached
assert "exceeded over the whole range" in reached["error"], reached
PY
expect 2 "the spec sweeps vehicle.mass_ratio" -- "$APOGEE" size --target-apogee-m 40000
expect 2 "vehicle.propellant_mass_kg is no numeric leaf of this spec" -- "$APOGEE" size --set vehicle.mass_ratio=6 \
  --target-apogee-m 40000 --solve-for vehicle.propellant_mass_kg

# One strategy that cannot fly the case (constant q without drag) fails in its place; the
# others are computed as usual, and the run exits 4 (dispersion, size and optimize alike).
nodrag=(--set vehicle.mass_ratio=4 --set vehicle.drag_coefficient=0)
expect 4 "constant-q fails on the nominal case: constant q is undefined without drag" -- \
  "$APOGEE" dispersion "${nodrag[@]}" --strategy constant-q,constant-mdot \
  --vary vehicle.dry_mass_kg=uniform:190:210 --samples 20 -o "$WORK/nodrag_disp.json"
expect 4 "constant-q has no value" -- "$APOGEE" size "${nodrag[@]}" --target-apogee-m 300000 \
  -o "$WORK/nodrag_size.json"
expect 4 "case 0, constant-q: constant q is undefined without drag" -- "$APOGEE" optimize \
  "${nodrag[@]}" -o "$WORK/nodrag_opt.json"
python3 - "$WORK" <<'PY' || fail "a failed strategy in its place"
import json, sys
w = sys.argv[1]
d = json.load(open(f"{w}/nodrag_disp.json"))["strategies"]
assert [(s["strategy"], s["status"]) for s in d] == [("constant_q", "failed"),
                                                     ("constant_mdot", "ok")], d
assert "without drag" in d[0]["error"] and d[1]["apogee_m"]["count"] == 20, d
z = json.load(open(f"{w}/nodrag_size.json"))["strategies"]
assert [(s["strategy"], s["status"]) for s in z] == [("constant_q", "failed"),
                                                     ("constant_mdot", "ok"), ("optimal", "ok")], z
assert all(abs(s["apogee_m"] - 300000) <= s["apogee_tolerance_m"] for s in z[1:]), z
o = json.load(open(f"{w}/nodrag_opt.json"))["cases"][0]
assert [o[s]["status"] for s in ("constant_q", "constant_mdot", "optimal")] == ["failed", "ok", "ok"]
PY

[ $failures -eq 0 ] || { echo "$failures check(s) failed"; exit 1; }
echo "all dispersion and sizing checks passed"
