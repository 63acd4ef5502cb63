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
# bookkeeping the output declares (meta.bookkeeping: evaluation counts, status words, the solver
# settings, the spec's path) and still catches a real change of a result. (The gradient searches
# stop on their slope well inside xtol_rel 1e-9; at 1e-3 they stop earlier, results within 1e-6.
# The constant-q error estimate is the 20-node quadrature against the 30-node one: round-off,
# 0 to 1.5e-11 m at any q, so it is compared absolutely, --atol 1e-9 m.)
for format in json jsonl csv; do
  "$APOGEE" optimize --quiet --format $format -o "xtol9.$format" || fail "optimize $format"
  "$APOGEE" optimize --quiet --format $format --set solver.xtol_rel=1e-3 -o "xtol3.$format" \
    || fail "optimize $format xtol 1e-3"
  run_compare "xtol9.$format" "xtol3.$format" --rtol 1e-6 --atol 1e-9
  [ "$rc" -eq 0 ] || fail "$format: xtol_rel 1e-9 vs 1e-3 at --rtol 1e-6 --atol 1e-9: exit $rc ($(head -c 300 out.txt))"
  run_compare "xtol9.$format" "xtol3.$format" --rtol 1e-6 --all-fields
  [ "$rc" -eq 1 ] || fail "$format: --all-fields must see the evaluation counts: exit $rc"
  "$APOGEE" optimize --quiet --format $format --set vehicle.diameter_m=0.3001 -o "wider.$format"
  run_compare "xtol9.$format" "wider.$format" --rtol 1e-6
  [ "$rc" -eq 1 ] || fail "$format: a 0.03 % wider rocket must differ at --rtol 1e-6: exit $rc"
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

if [ "$failures" -ne 0 ]; then
  echo "$failures check(s) failed"
  exit 1
fi
echo "PASS"
