#!/usr/bin/env bash
# Regression cases: for each tests/regression/CASE/ run `apogee optimize` on spec.json and
# compare the output with expected.json, expected.jsonl and expected.csv (each present one) through
# `apogee compare --rtol 1e-9 --no-error-estimates`, plus the case's compare.args if it has one
# (tests/regression/README.md says why that tolerance and how to regenerate the files).
# Usage: bash test_regression.sh /path/to/apogee /path/to/source_root
# Exit 0: pass; non-zero: fail; 77: skipped.
set -u

APOGEE=${1:?usage: test_regression.sh APOGEE SOURCE_ROOT}
ROOT=${2:?usage: test_regression.sh APOGEE SOURCE_ROOT}
[ -x "$APOGEE" ] || { echo "SKIP: $APOGEE is not executable"; exit 77; }
[ -d "$ROOT/tests/regression" ] || { echo "SKIP: no $ROOT/tests/regression"; exit 77; }

WORK=$(mktemp -d "${TMPDIR:-/tmp}/apogee-regression.XXXXXX") || exit 1
trap 'rm -rf "$WORK"' EXIT

# The spec path is recorded in meta.spec: run from the source root with the same relative path
# as when the expected files were made.
cd "$ROOT" || exit 1

failures=0
cases=0
for dir in tests/regression/*/; do
  dir=${dir%/}
  [ -f "$dir/spec.json" ] || continue
  cases=$((cases + 1))
  for format in json jsonl csv; do
    expected=$dir/expected.$format
    [ -f "$expected" ] || continue
    actual=$WORK/$(basename "$dir").$format
    if ! "$APOGEE" optimize "$dir/spec.json" --format "$format" -o "$actual"; then
      echo "FAIL: $dir ($format): apogee optimize failed"
      failures=$((failures + 1))
      continue
    fi
    # A case's compare.args (one option per line, # comments) adds the tolerances and ignored
    # keys of what its solvers determine less tightly; each is justified in the file.
    extra=()
    if [ -f "$dir/compare.args" ]; then
      mapfile -t extra < <(grep -v '^[[:space:]]*\(#\|$\)' "$dir/compare.args")
    fi
    # --no-error-estimates: the run is deterministic, so an apogee is pinned to 1e-9 like every
    # number, not to three times its error estimate (which CI checks across builds allow).
    if "$APOGEE" compare "$expected" "$actual" --rtol 1e-9 --no-error-estimates "${extra[@]}"; then
      echo "ok: $dir ($format)"
    else
      echo "FAIL: $dir ($format): $actual differs from $expected (lines above)"
      failures=$((failures + 1))
    fi
  done
done

[ "$cases" -gt 0 ] || { echo "SKIP: no regression case"; exit 77; }
if [ "$failures" -ne 0 ]; then
  echo "$failures regression check(s) failed; if the change is intended, regenerate as in" \
       "tests/regression/README.md and review the diff"
  exit 1
fi
echo "PASS: $cases regression case(s)"
