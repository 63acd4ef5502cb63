#!/usr/bin/env bash
# Sweeps (docs/reference/sweeps.md): shards concatenate to the unsharded run byte for byte, the
# output does not depend on the thread count, the GNU parallel recipe works, --max-cases refuses
# oversized sweeps with their count.
#   bash test_sweeps.sh /path/to/apogee /path/to/source_root
set -u
apogee=${1:?usage: test_sweeps.sh APOGEE SOURCE_ROOT}
[[ -x "$apogee" ]] || { echo "SKIP: $apogee is not an executable"; exit 77; }
apogee=$(realpath "$apogee")
work=$(mktemp -d "${TMPDIR:-/tmp}/apogee-sweeps.XXXXXX")
trap 'rm -rf "$work"' EXIT
passed=0
failed=0
check() {  # check NAME COMMAND...: passes when the command succeeds
  local name=$1
  shift
  if "$@"; then
    passed=$((passed + 1))
    echo "ok   $name"
  else
    failed=$((failed + 1))
    echo "FAIL $name"
  fi
}
sweep=(--set vehicle.mass_ratio=2:10:0.25 --set vehicle.drag_coefficient=0.8,0.9 --quiet)  # 66 cases

for format in csv jsonl; do
  "$apogee" optimize "${sweep[@]}" --format "$format" --threads 1 >"$work/whole.$format"
  "$apogee" optimize "${sweep[@]}" --format "$format" --threads 2 >"$work/threads2.$format"
  check "$format: --threads 1 and 2 give the same bytes" cmp -s "$work/whole.$format" "$work/threads2.$format"
  for n in 1 2 3 7; do
    : >"$work/cat.$format"
    for k in $(seq 1 $n); do
      "$apogee" optimize "${sweep[@]}" --format "$format" --shard "$k/$n" >>"$work/cat.$format"
    done
    check "$format: $n shards concatenate to the whole run" cmp -s "$work/whole.$format" "$work/cat.$format"
  done
done
lines=$(wc -l <"$work/whole.csv")
check "csv: a header and the same number of rows for each of the 66 cases" test $(((lines - 1) % 66)) -eq 0

if command -v parallel >/dev/null; then
  (cd "$work" && parallel -j2 "$apogee" optimize "${sweep[@]}" --format csv --threads 1 --shard {}/4 -o part-{}.csv ::: 1 2 3 4)
  cat "$work"/part-{1..4}.csv >"$work/parallel.csv"
  check "GNU parallel recipe (sweeps.md) equals the whole run" cmp -s "$work/whole.csv" "$work/parallel.csv"
elif [[ -n ${APOGEE_TEST_REQUIRE_ALL:-} ]]; then
  check "GNU parallel is installed (scripts/setup --with-sweep-tools) for the recipe of sweeps.md" false
else
  echo "SKIP (at the end): GNU parallel not installed (scripts/setup --with-sweep-tools); recipe not run"
  skipped=1
fi

"$apogee" optimize --set vehicle.mass_ratio=2:10:0.001 --max-cases 1000 >"$work/out" 2>"$work/err"
rc=$?
check "--max-cases refuses 8001 cases with exit 2" test $rc -eq 2
check "--max-cases message gives the count" grep -q "8001 cases" "$work/err"
check "--max-cases refusal prints nothing on stdout" test ! -s "$work/out"
"$apogee" optimize --shard 1/2 >/dev/null 2>"$work/err"
check "--shard with --format json is refused (exit 2)" test $? -eq 2
for bad in 0/2 3/2 x/2 1/0; do
  "$apogee" optimize --format csv --shard "$bad" >/dev/null 2>&1
  check "--shard $bad is refused (exit 2)" test $? -eq 2
done
# Progress by time: --progress draws the bar from the start, case by case, and ends its line;
# without it (stderr not a terminal here) nothing is drawn.
"$apogee" optimize --set vehicle.mass_ratio=2:3:0.5 --format csv --progress >/dev/null 2>"$work/err"
check "--progress draws the bar and its last state" grep -q "100.0% 3/3 cases" "$work/err"
"$apogee" optimize --set vehicle.mass_ratio=2:3:0.5 --format csv >/dev/null 2>"$work/err"
check "no progress bar when stderr is not a terminal" test "$(grep -c "cases/s" "$work/err")" = 0
# The paper's unbounded optimal programs are impulses: one note for the run, counting them.
check "one note counts the impulse-like programs" grep -q "the optimal program of 3 of 3 case(s) is impulse-like" "$work/err"
echo "$passed passed, $failed failed"
[[ $failed -eq 0 ]] || exit 1
[[ -z ${skipped:-} ]] || exit 77
