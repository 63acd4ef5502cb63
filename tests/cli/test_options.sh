#!/usr/bin/env bash
# Options and values the CLI refuses instead of saturating, guessing or letting through (exit 2,
# the option and the value named, nothing on standard output): seeds out of 64 bits, a NaN
# percentile, a hexadecimal number in a --set list, an empty -o, two outputs naming one file, a
# misspelt leaf given to --vary or --solve-for (named with the closest leaf), a leaf given twice
# to --vary, an empty element of a --strategy list. And what replaces them works: the widths of
# --vary as percentages and the spec's nominal value as the center.
# Usage: bash test_options.sh /path/to/apogee /path/to/source_root
set -u
APOGEE=${1:?usage: test_options.sh APOGEE SOURCE_ROOT}
ROOT=${2:?usage: test_options.sh APOGEE SOURCE_ROOT}
WORK=$(mktemp -d "${TMPDIR:-/tmp}/apogee-options.XXXXXX") || exit 1
trap 'rm -rf "$WORK"' EXIT
cd "$WORK" || exit 1
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
refused() { # refused NAME FRAGMENT -- CMD...: exit 2, FRAGMENT on stderr, stdout empty
  local name=$1 fragment=$2
  shift 3
  "$@" >out 2>err </dev/null
  local rc=$?
  if [ $rc -ne 2 ] || [ -s out ] || ! grep -qF -- "$fragment" err; then
    fail "$name: exit $rc, stderr: $(head -c 300 err)"
  fi
}
one=(--set vehicle.mass_ratio=4)
cd_vary=(--vary vehicle.drag_coefficient=normal:0.9:0.05 --samples 10)

refused "seed above 2^64 - 1" "--seed 18446744073709551616: a seed is a whole number" -- \
  "$APOGEE" dispersion "${one[@]}" "${cd_vary[@]}" --seed 18446744073709551616
refused "negative seed" "--seed -1: a seed is a whole number" -- \
  "$APOGEE" dispersion "${one[@]}" "${cd_vary[@]}" --seed -1
refused "robust nan" "--robust: the percentile must be a number from 0 to 100" -- \
  "$APOGEE" dispersion "${one[@]}" "${cd_vary[@]}" --robust nan
refused "hex in a --set list" 'value "0x4": expected a number in decimal notation' -- \
  "$APOGEE" optimize --set vehicle.mass_ratio=0x4,6
refused "empty -o" "an empty file name" -- "$APOGEE" optimize "${one[@]}" -o ""
refused "-o and --samples-out the same file" "-o and --samples-out name the same file" -- \
  "$APOGEE" dispersion "${one[@]}" "${cd_vary[@]}" -o s.json --samples-out ./s.json
[ -e s.json ] && fail "a refused run wrote s.json"
refused "misspelt --vary leaf" 'unknown numeric leaf "vehicle.drag_coeficient"; did you mean "vehicle.drag_coefficient"?' -- \
  "$APOGEE" dispersion "${one[@]}" --vary vehicle.drag_coeficient=normal:0.9:0.05
refused "misspelt --solve-for leaf" 'unknown numeric leaf "vehicle.diamter_m"; did you mean "vehicle.diameter_m"?' -- \
  "$APOGEE" size "${one[@]}" --solve-for vehicle.diamter_m --target-apogee-m 30000
refused "a leaf twice in --vary" "--vary vehicle.drag_coefficient: the leaf is given twice" -- \
  "$APOGEE" dispersion "${one[@]}" --vary vehicle.drag_coefficient=normal:0.9:0.05 \
  --vary vehicle.drag_coefficient=normal:1:0.05
for list in "constant-q," ",optimal" "constant-q,,optimal" ""; do
  refused "--strategy '$list'" "--strategy: an empty strategy name" -- \
    "$APOGEE" optimize "${one[@]}" --strategy "$list"
done
refused "a percentage center" "only the width may be a percentage" -- \
  "$APOGEE" dispersion "${one[@]}" --vary vehicle.drag_coefficient=normal:10%:0.1

# --vary widths as people state them: 10 % of the spec's own value is the absolute form's
# samples, bit for bit (the meta block states the absolute form).
"$APOGEE" dispersion "${one[@]}" --vary vehicle.drag_coefficient=normal:nominal:10% --samples 30 \
  --strategy constant-q --samples-out rel.jsonl -o rel.json &&
  "$APOGEE" dispersion "${one[@]}" --vary vehicle.drag_coefficient=normal:0.9:0.09 --samples 30 \
  --strategy constant-q --samples-out abs.jsonl -o abs.json || fail "dispersion with a relative width"
cmp -s rel.jsonl abs.jsonl || fail "normal:nominal:10% and normal:0.9:0.09 draw other samples"
grep -q '"distribution": "normal:0.9:0.09"' rel.json || fail "meta.vary does not state the absolute form"

[ "$failures" -eq 0 ] || { echo "$failures check(s) failed"; exit 1; }
echo "PASS: options refused and relative widths"
