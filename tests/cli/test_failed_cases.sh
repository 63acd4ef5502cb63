#!/usr/bin/env bash
# A sweep survives a failing case (docs/reference/sweeps.md): every case is computed, a case whose
# physics fails is written in its place with "status": "failed" and its error (JSON, JSON Lines,
# CSV), the run ends with exit 4 and a summary on stderr, and -o still writes the whole file
# atomically; --fail-fast restores stop-at-first-failure (exit 3, nothing written). And
# `optimize --strategy LIST` computes and writes only the strategies asked for.
# Usage: bash test_failed_cases.sh /path/to/apogee /path/to/source_root
# Exit 0: pass; non-zero: fail; 77: skipped.
set -u

APOGEE=${1:?usage: test_failed_cases.sh APOGEE SOURCE_ROOT}
ROOT=${2:?usage: test_failed_cases.sh APOGEE SOURCE_ROOT}
[ -x "$APOGEE" ] || { echo "SKIP: $APOGEE is not executable"; exit 77; }
command -v python3 >/dev/null || { echo "SKIP: python3 is needed to read the output"; exit 77; }

WORK=$(mktemp -d "${TMPDIR:-/tmp}/apogee-failed.XXXXXX") || exit 1
trap 'rm -rf "$WORK"' EXIT
cd "$WORK" || exit 1
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
ok() { echo "ok: $*"; }

# Case 1 of 2 has no drag: constant q is undefined there, so that strategy fails alone; the
# constant flow and the optimal program are computed and written as usual (issue: one failing
# strategy used to lose the whole case).
sweep=(--set vehicle.mass_ratio=4 --set vehicle.drag_coefficient=0.9,0)
for format in json jsonl csv; do
  "$APOGEE" optimize "${sweep[@]}" --format "$format" -o "out.$format" 2>err
  rc=$?
  [ $rc -eq 4 ] && ok "$format: exit 4" || fail "$format: exit $rc, expected 4"
  grep -q "1 of 2 cases failed (first: case 1, constant-q: constant q is undefined without drag" err \
    && ok "$format: summary on stderr" || fail "$format: summary: $(cat err)"
  python3 - "out.$format" "$format" <<'PY' && ok "$format: every strategy written, constant q failed" \
    || fail "$format: content"
import csv, json, sys
path, fmt = sys.argv[1:]
if fmt == "csv":
    rows = list(csv.DictReader(open(path)))
    assert [(r["case"], r["strategy"], r["status"]) for r in rows] == [
        ("0", "constant_q", "ok"), ("0", "constant_mdot", "ok"), ("0", "optimal", "ok"),
        ("1", "constant_q", "failed"), ("1", "constant_mdot", "ok"), ("1", "optimal", "ok")], rows
    assert rows[3]["apogee_m"] == "" and "without drag" in rows[3]["error"]
    assert float(rows[4]["apogee_m"]) > 0 and float(rows[5]["apogee_m"]) > 0
    assert all(r["error"] == "" for i, r in enumerate(rows) if i != 3)
else:
    if fmt == "json":
        cases = json.load(open(path))["cases"]
    else:
        lines = [json.loads(l) for l in open(path)]
        assert "meta" in lines[0]
        cases = lines[1:]
    assert [c["status"] for c in cases] == ["ok", "failed"], cases
    assert cases[0]["constant_q"]["apogee_m"] > 0
    assert cases[1]["case"] == 1 and cases[1]["parameters"] == {"vehicle.drag_coefficient": 0}
    q = cases[1]["constant_q"]
    assert list(q) == ["status", "error"] and q["status"] == "failed", q
    assert "without drag" in q["error"]
    for s in ("constant_mdot", "optimal"):
        assert cases[1][s]["status"] == "ok" and cases[1][s]["apogee_m"] > 0, cases[1][s]
PY
done
ls -A | grep -q '\.tmp' && fail "a temporary file was left: $(ls -A)" || ok "no temporary file left"

# --fail-fast: the first failure ends the run, exit 3, the previous file untouched.
echo previous >kept.json
"$APOGEE" optimize "${sweep[@]}" --fail-fast -o kept.json 2>err
rc=$?
[ $rc -eq 3 ] && [ "$(cat kept.json)" = previous ] && grep -q "case 1:" err \
  && ok "--fail-fast: exit 3, file untouched, the case named" || fail "--fail-fast: exit $rc, $(cat err)"

# --strategy: only what is asked for, in JSON and CSV.
"$APOGEE" optimize --set vehicle.mass_ratio=4 --strategy constant-mdot -o one.json \
  && "$APOGEE" optimize --set vehicle.mass_ratio=4 --strategy optimal,constant-q --format csv \
     -o two.csv && "$APOGEE" optimize --set vehicle.mass_ratio=4 -o all.json \
  || fail "--strategy runs"
python3 - <<'PY' && ok "--strategy writes only the strategies asked for" || fail "--strategy content"
import csv, json
one = json.load(open("one.json"))["cases"][0]
all_ = json.load(open("all.json"))["cases"][0]
assert "constant_q" not in one and "optimal" not in one and "constant_mdot" in one, list(one)
# Without the optimal program there is no fraction of it; the rest is the full run's result.
assert "apogee_fraction_of_optimal" not in one["constant_mdot"]
full = dict(all_["constant_mdot"]); full.pop("apogee_fraction_of_optimal")
assert one["constant_mdot"] == full
rows = list(csv.DictReader(open("two.csv")))
assert [r["strategy"] for r in rows] == ["constant_q", "optimal"], rows
PY
"$APOGEE" optimize --strategy constant-x 2>err >/dev/null
[ $? -eq 2 ] && ok "--strategy with an unknown name: exit 2" || fail "--strategy constant-x accepted"

if [ "$failures" -ne 0 ]; then
  echo "$failures check(s) failed"
  exit 1
fi
echo "PASS: failed cases are results; --strategy"
