#!/usr/bin/env bash
# apogee compare on real outputs of `apogee optimize` (JSON, JSON Lines, CSV), as CI runs it.
# Usage: bash test_compare.sh /path/to/apogee /path/to/source_root
# Exit 0: pass; non-zero: fail; 77: skipped.
set -u

APOGEE=${1:?usage: test_compare.sh APOGEE SOURCE_ROOT}
[ -x "$APOGEE" ] || { echo "SKIP: $APOGEE is not executable"; exit 77; }
command -v awk >/dev/null || { echo "SKIP: awk not found"; exit 77; }

WORK=$(mktemp -d "${TMPDIR:-/tmp}/apogee-compare.XXXXXX") || exit 1
trap 'rm -rf "$WORK"' EXIT
cd "$WORK" || exit 1

failures=0
fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}

# Runs apogee compare; sets rc, and leaves its stdout in out.txt and stderr in err.txt.
run_compare() {
  "$APOGEE" compare "$@" >out.txt 2>err.txt
  rc=$?
}

# Writes to $2 the output $1 with the first constant_q apogee_m (case 0) moved by 1e-3 relative.
nudge() {
  local format=$1 in=$2 out=$3
  case $format in
    json | jsonl)
      # The first "apogee_m" of the file (JSON) or of line 2 (JSON Lines) is case 0, constant_q.
      awk -v jsonl="$([ "$format" = jsonl ] && echo 1 || echo 0)" '
        !done && (!jsonl || NR == 2) && match($0, /"apogee_m": ?-?[0-9.eE+-]+/) {
          text = substr($0, RSTART, RLENGTH)
          sub(/"apogee_m": ?/, "", text)
          sep = (substr($0, RSTART + 10, 1) == " ") ? " " : ""
          $0 = substr($0, 1, RSTART - 1) "\"apogee_m\":" sep sprintf("%.17g", text * 1.001) \
               substr($0, RSTART + RLENGTH)
          done = 1
        }
        { print }' "$in" >"$out"
      ;;
    csv)
      # Row 2 is case 0, constant_q; the apogee_m column is found by its header.
      awk -F, -v OFS=, '
        NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "apogee_m") col = i }
        NR == 2 && col { $col = sprintf("%.17g", $col * 1.001) }
        { print }' "$in" >"$out"
      ;;
  esac
}

# Writes to $2 a malformed copy of $1: truncated JSON, a broken JSON Lines line, a ragged CSV row.
break_file() {
  local format=$1 in=$2 out=$3
  case $format in
    json) head -c "$(($(wc -c <"$in") / 2))" "$in" >"$out" ;;
    jsonl) awk 'NR == 2 { print substr($0, 1, length($0) / 2); next } { print }' "$in" >"$out" ;;
    csv) awk 'NR == 3 { print $0 ",extra"; next } { print }' "$in" >"$out" ;;
  esac
}

for format in json jsonl csv; do
  base=base.$format
  if ! "$APOGEE" optimize --format "$format" >"$base" 2>optimize_err.txt; then
    fail "$format: apogee optimize failed: $(cat optimize_err.txt)"
    continue
  fi
  cp "$base" same.$format

  # Identical files: exit 0, nothing on stdout, the summary on stderr.
  run_compare "$base" same.$format
  [ "$rc" -eq 0 ] || fail "$format: identical files: exit $rc, expected 0 ($(cat err.txt))"
  [ ! -s out.txt ] || fail "$format: identical files: stdout not empty: $(cat out.txt)"
  grep -q "fields in 3 cases match (rtol 1e-09, atol 0, error estimates x3)" err.txt ||
    fail "$format: identical files: no match summary on stderr: $(cat err.txt)"

  # One number moved by 1e-3 relative: exit 1, one line naming the case and the key.
  nudge "$format" "$base" nudged.$format
  if cmp -s "$base" nudged.$format; then
    fail "$format: the test could not change apogee_m"
    continue
  fi
  run_compare "$base" nudged.$format
  [ "$rc" -eq 1 ] || fail "$format: changed by 1e-3: exit $rc, expected 1 ($(cat err.txt))"
  [ "$(wc -l <out.txt)" -eq 1 ] || fail "$format: changed by 1e-3: expected one line, got: $(cat out.txt)"
  grep -Eq '^case 0  constant_q\.apogee_m  expected [0-9.]+  actual [0-9.]+  rel 1\.0e-03$' out.txt ||
    fail "$format: changed by 1e-3: the line does not name case 0 and constant_q.apogee_m: $(cat out.txt)"
  grep -q "1 difference" err.txt || fail "$format: changed by 1e-3: no summary on stderr: $(cat err.txt)"

  # ... within --rtol 1e-2: exit 0.
  run_compare "$base" nudged.$format --rtol 1e-2
  [ "$rc" -eq 0 ] || fail "$format: --rtol 1e-2: exit $rc, expected 0 ($(cat out.txt) $(cat err.txt))"
  [ ! -s out.txt ] || fail "$format: --rtol 1e-2: stdout not empty"

  # ... or with the key ignored: exit 0.
  run_compare "$base" nudged.$format --ignore constant_q.apogee_m
  [ "$rc" -eq 0 ] || fail "$format: --ignore constant_q.apogee_m: exit $rc, expected 0"

  # Malformed file, on either side: exit 2, nothing on stdout, the file named on stderr.
  break_file "$format" "$base" broken.$format
  for order in "$base broken.$format" "broken.$format $base"; do
    # shellcheck disable=SC2086
    run_compare $order
    [ "$rc" -eq 2 ] || fail "$format: malformed ($order): exit $rc, expected 2"
    [ ! -s out.txt ] || fail "$format: malformed ($order): stdout not empty: $(cat out.txt)"
    grep -q "broken.$format" err.txt || fail "$format: malformed ($order): file not named: $(cat err.txt)"
  done
done

# JSON and JSON Lines of the same run compare equal; CSV against JSON is bad usage.
if [ -s base.json ] && [ -s base.jsonl ] && [ -s base.csv ]; then
  run_compare base.json base.jsonl
  [ "$rc" -eq 0 ] || fail "json vs jsonl: exit $rc, expected 0 ($(cat out.txt | head -5))"
  run_compare base.json base.csv
  [ "$rc" -eq 2 ] || fail "json vs csv: exit $rc, expected 2"
fi

# A missing file: exit 2, named.
run_compare base.json does-not-exist.json
[ "$rc" -eq 2 ] || fail "missing file: exit $rc, expected 2"
grep -q "does-not-exist.json" err.txt || fail "missing file: not named: $(cat err.txt)"

# Usage errors: exit 2.
run_compare base.json
[ "$rc" -eq 2 ] || fail "one file only: exit $rc, expected 2"
run_compare base.json base.json --rtol -1
[ "$rc" -eq 2 ] || fail "--rtol -1: exit $rc, expected 2"

# CI use: two runs whose solver settings differ agree in their results; compare ignores the
# bookkeeping the code flags (evaluation counts, status words, the solver settings, the spec's
# path) and still catches a real change of a result. (The paper's gradient searches stop on
# their slope well inside xtol_rel 1e-9; at 1e-3 they stop earlier, results within 1e-6. The
# constant-q error estimate, the 20-node quadrature against the 30-node one, is round-off: 0 to
# 1.5e-11 m at any q, matched within the apogee's tolerance. tests/cli/test_compare_ci.sh has
# the other models.)
for format in json jsonl csv; do
  "$APOGEE" optimize --quiet --format $format -o "xtol9.$format" || fail "optimize $format"
  "$APOGEE" optimize --quiet --format $format --set solver.xtol_rel=1e-3 -o "xtol3.$format" \
    || fail "optimize $format xtol 1e-3"
  run_compare "xtol9.$format" "xtol3.$format" --rtol 1e-6
  [ "$rc" -eq 0 ] || fail "$format: xtol_rel 1e-9 vs 1e-3 at --rtol 1e-6: exit $rc ($(head -c 300 out.txt))"
  run_compare "xtol9.$format" "xtol3.$format" --rtol 1e-6 --all-fields
  [ "$rc" -eq 1 ] || fail "$format: --all-fields must see the evaluation counts: exit $rc"
  "$APOGEE" optimize --quiet --format $format --set vehicle.diameter_m=0.3001 -o "wider.$format"
  run_compare "xtol9.$format" "wider.$format" --rtol 1e-6
  [ "$rc" -eq 1 ] || fail "$format: a 0.03 % wider rocket must differ at --rtol 1e-6: exit $rc"
  "$APOGEE" optimize --quiet --format $format --set vehicle.dry_mass_kg=200.2 -o "heavier.$format"
  run_compare "xtol9.$format" "heavier.$format" --rtol 1e-6
  [ "$rc" -eq 1 ] && grep -q 'constant_q\.apogee_m' out.txt ||
    fail "$format: a 0.1 % heavier dry mass must differ at --rtol 1e-6 in the apogees: exit $rc"
done
python3 -c 'import json,sys; m=json.load(open(sys.argv[1]))["meta"]; assert "meta.spec" in m["bookkeeping"] and "evaluations" in m["bookkeeping"], m.get("bookkeeping")' xtol9.json \
  || fail "meta.bookkeeping lists the bookkeeping"

# - reads one side from standard input; --strict compares bytes.
"$APOGEE" optimize --quiet | "$APOGEE" compare xtol9.json - --strict 2>err.txt
[ "$?" -eq 0 ] || fail "compare FILE - --strict on the same run: $(cat err.txt)"
"$APOGEE" compare xtol9.json xtol3.json --strict 2>err.txt
rc=$?
[ "$rc" -eq 1 ] && grep -q "differ at byte" err.txt || fail "--strict on two runs: exit $rc, $(cat err.txt)"
"$APOGEE" compare - - </dev/null 2>err.txt
[ "$?" -eq 2 ] || fail "compare - -: expected a usage error"

# Outputs of different kinds: one line naming both files and their kinds, exit 2; each kind
# read and compared with itself (the kind of a CSV told by its columns, as each output writes
# them).
"$APOGEE" optimize --quiet --format csv --set vehicle.mass_ratio=4 -o kind.optimize.csv
"$APOGEE" simulate --format csv --set vehicle.mass_ratio=4 -o kind.simulate.csv
"$APOGEE" simulate --format csv --summary --set vehicle.mass_ratio=4 -o kind.summary.csv
"$APOGEE" curve --format csv --set vehicle.mass_ratio=4 -o kind.curve.csv
"$APOGEE" dispersion --vary vehicle.drag_coefficient=normal:0.9:0.05 --samples 20 \
  --set vehicle.mass_ratio=4 --strategy constant-q,constant-mdot --format csv -o kind.dispersion.csv
"$APOGEE" size --set vehicle.mass_ratio=4 --target-apogee-m 40000 --strategy constant-q \
  --format csv -o kind.size.csv
"$APOGEE" optimize --quiet --format json --set vehicle.mass_ratio=4 -o kind.optimize.json
"$APOGEE" simulate --format json --set vehicle.mass_ratio=4 -o kind.simulate.json
"$APOGEE" size --set vehicle.mass_ratio=4 --target-apogee-m 40000 --strategy constant-q \
  --format json -o kind.size.json
kind_of() { case $1 in *summary*) echo simulate ;; *) basename "$1" | cut -d. -f2 ;; esac; }
for a in kind.*.csv kind.*.json; do
  run_compare "$a" "$a"
  [ "$rc" -eq 0 ] || fail "$a against itself: exit $rc: $(head -c 300 err.txt)"
  for b in kind.*.csv kind.*.json; do
    [ "${a##*.}" = "${b##*.}" ] || continue
    ka=$(kind_of "$a") kb=$(kind_of "$b")
    [ "$ka" != "$kb" ] || continue
    run_compare "$a" "$b"
    [ "$rc" -eq 2 ] && [ ! -s out.txt ] && [ "$(wc -l <err.txt)" -eq 1 ] &&
      grep -q "$b: an\? $kb output, but $a is an\? $ka output: different kinds of output" err.txt ||
      fail "$a against $b: exit $rc, expected one line naming both kinds: $(head -c 300 err.txt) $(head -c 200 out.txt)"
  done
done
# Dispersion and size CSVs compare per strategy: a changed mean is one line naming it.
awk -F, -v OFS=, 'NR == 2 { $8 = $8 * 1.001 } { print }' kind.dispersion.csv >nudged.dispersion.csv
run_compare kind.dispersion.csv nudged.dispersion.csv
[ "$rc" -eq 1 ] && grep -Eq '^strategy constant_q  apogee_m\.mean  expected [0-9.]+  actual [0-9.]+  rel 1\.0e-03$' out.txt ||
  fail "dispersion CSV: a changed mean: exit $rc: $(head -3 out.txt) $(head -c 200 err.txt)"

# A key twice in one JSON object, in either file: exit 2, the file and the line named.
awk 'NR == 1 { print; next } /"apogee_m":/ && !done { sub(/"apogee_m":/, "\"apogee_m\": 0, \"apogee_m\":"); done = 1 } { print }' \
  kind.optimize.json >dup.json
line=$(grep -n '"apogee_m": 0, "apogee_m":' dup.json | head -1 | cut -d: -f1)
for order in "kind.optimize.json dup.json" "dup.json kind.optimize.json"; do
  # shellcheck disable=SC2086
  run_compare $order
  [ "$rc" -eq 2 ] && grep -q "dup.json: line $line: duplicate key /cases/0/constant_q/apogee_m" err.txt ||
    fail "duplicate key ($order): exit $rc: $(cat err.txt)"
done

# Malformed tolerances and keys: exit 2, the option and the value named.
for bad in "--tol apogee_m=1e-3=4" "--tol apogee_m=-1" "--tol apogee_m=nan" "--tol apogee_m=inf" \
  "--tol apogee_m=0x10" "--tol =1e-3" "--tol apogee_m" "--tol a..b=1" "--rtol nan" "--rtol inf" \
  "--rtol -1e-9" "--atol 1e-3x" "--atol -1"; do
  # shellcheck disable=SC2086
  run_compare kind.optimize.json kind.optimize.json $bad
  option=${bad%% *} value=${bad#* }
  [ "$rc" -eq 2 ] && grep -q -- "$option" err.txt && grep -qF -- "$value" err.txt ||
    fail "$bad: exit $rc, expected a usage error naming it: $(cat err.txt)"
done

if [ "$failures" -ne 0 ]; then
  echo "$failures check(s) failed"
  exit 1
fi
echo "PASS"
