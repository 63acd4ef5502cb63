#!/usr/bin/env bash
# apogee init (docs/reference/cli.md, "init"): the starting specs run as they are, from anywhere; the
# motor rocket's guesses follow its .eng header; bad requests are usage or input errors.
#   bash test_init.sh /path/to/apogee /path/to/source_root
set -u
apogee=$(realpath "${1:?usage: test_init.sh APOGEE SOURCE_ROOT}")
root=$(realpath "${2:?usage: test_init.sh APOGEE SOURCE_ROOT}")
[[ -x "$apogee" ]] || { echo "SKIP: $apogee is not an executable"; exit 77; }
work=$(mktemp -d "${TMPDIR:-/tmp}/apogee-init.XXXXXX")
trap 'rm -rf "$work"' EXIT
passed=0 failed=0
check() {
  local name=$1
  shift
  if "$@"; then passed=$((passed + 1)); echo "ok   $name"; else failed=$((failed + 1)); echo "FAIL $name"; fi
}
motor=$root/configs/motors/Cesaroni_M1670.eng
mkdir -p "$work/a/b"
cd "$work/a" || exit 1
check "init --motor -o b/rocket.json" "$apogee" init --motor "$motor" -o b/rocket.json
check "the spec runs from another folder: every strategy" bash -c \
  'cd / && "$0" optimize "$1" --format csv -o "$2"' "$apogee" "$work/a/b/rocket.json" "$work/m.csv"
check "the motor's own flight is computed" grep -q '^0,thrust_curve,ok,' "$work/m.csv"
check "the path in the spec is relative to the spec's folder" \
  grep -q "\"thrust_curve\": \"$(realpath --relative-to="$work/a/b" "$motor")\"" b/rocket.json
# The guesses from the M1670's header: 75 mm -> 1.35 x 75 = 101.25 -> 0.101 m; 5.231 kg loaded.
check "the diameter from the motor's" grep -q '"diameter_m": 0.101' b/rocket.json
check "the dry mass from the motor's" grep -q '"dry_mass_kg": 5.231' b/rocket.json
check "the description says what was guessed" grep -q 'CTI M1670-BS (apogee init)' b/rocket.json
check "init --isp to standard output runs through optimize -" bash -c \
  '"$0" init --isp 230 | "$0" optimize - --format csv >"$1"' "$apogee" "$work/l.csv"
check "the liquid concept: three strategies, all ok" test "$(grep -c ',ok,' "$work/l.csv")" -eq 3
check "the default is a liquid concept at 250 s" bash -c '"$0" init | grep -q "\"isp_s\": 250"' "$apogee"
# Refusals: exit 2, nothing written.
"$apogee" init --isp 230 -o b/rocket.json 2>"$work/err"
check "an existing -o is refused (exit 2)" test $? -eq 2
check "... naming it and --force" grep -q 'b/rocket.json: exists; choose another name or give --force' "$work/err"
check "--force replaces it" "$apogee" init --isp 230 -o b/rocket.json --force
check "... with the liquid concept" grep -q '"isp_s": 230' b/rocket.json
"$apogee" init --isp 230 --motor "$motor" >"$work/out" 2>"$work/err"
check "--motor and --isp together: exit 2" test $? -eq 2
check "... nothing on stdout" test ! -s "$work/out"
"$apogee" init --isp 0 >/dev/null 2>&1
check "--isp 0: exit 2" test $? -eq 2
printf 'M1 29 100 0 0.1 0.05 X\n0 10\n1 0\n' >"$work/bad.eng"
"$apogee" init --motor "$work/bad.eng" -o new.json 2>"$work/err"
check "a bad .eng: exit 2" test $? -eq 2
check "... FILE:LINE and the rule" grep -q 'bad.eng:1: the total mass (0.05 kg) must exceed' "$work/err"
check "... no spec written" test ! -e new.json
printf 'time_s,thrust_N\n0,10\n1,0\n' >"$work/curve.csv"
"$apogee" init --motor "$work/curve.csv" 2>"$work/err"
check "a CSV curve: exit 2, it cannot give the masses" grep -q 'needs a RASP .eng file' "$work/err"
echo "$passed passed, $failed failed"
[[ $failed -eq 0 ]]
