#!/usr/bin/env bash
# Exit codes (docs/reference/errors.md): 0 ok, 1 compare differences, 2 bad usage, a bad spec or a
# bad input file, 3 physics or numerics failure, 4 some cases of an optimize sweep failed (each
# written in its place, marked failed). Errors go to stderr, never to stdout.
#
#   bash test_exit_codes.sh /path/to/apogee /path/to/source_root
set -u

apogee=${1:?usage: test_exit_codes.sh APOGEE SOURCE_ROOT}
root=${2:?usage: test_exit_codes.sh APOGEE SOURCE_ROOT}
if [[ ! -x "$apogee" ]]; then
  echo "SKIP: $apogee is not an executable"
  exit 77
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/apogee-exit-codes.XXXXXX")
trap 'rm -rf "$work"' EXIT
out="$work/stdout"
err="$work/stderr"

passed=0
failed=0
failures=()

# expect NAME RC STDOUT(empty|nonempty|any) STDERR_FRAGMENT|"" -- ARGS...
expect() {
  local name=$1 want_rc=$2 want_out=$3 fragment=$4
  shift 5
  local rc problems=()
  timeout 120 "$apogee" "$@" >"$out" 2>"$err" </dev/null
  rc=$?
  [[ $rc -eq $want_rc ]] || problems+=("exit code $rc, expected $want_rc")
  case $want_out in
    empty) [[ -s "$out" ]] && problems+=("stdout not empty ($(wc -c <"$out") bytes)") ;;
    nonempty) [[ -s "$out" ]] || problems+=("stdout empty") ;;
  esac
  if [[ -n "$fragment" ]]; then
    grep -qF -- "$fragment" "$out" "$err" || problems+=("output lacks: $fragment")
  fi
  if [[ $want_rc -ge 2 ]]; then
    [[ -s "$err" ]] || problems+=("no message on stderr")
    grep -q '^apogee: ' "$err" || problems+=("stderr lacks the 'apogee: ' prefix")
  fi
  if [[ ${#problems[@]} -eq 0 ]]; then
    passed=$((passed + 1))
    echo "ok   $name"
  else
    failed=$((failed + 1))
    failures+=("$name")
    echo "FAIL $name: $(IFS=';'; echo "${problems[*]}")"
    echo "     stderr: $(head -c 400 "$err")"
  fi
}

# 0: help, version, a good run.
expect "--help exits 0" 0 nonempty "Exit codes" -- --help
expect "--help names exit code 2" 0 nonempty "2 bad usage, a bad spec or a bad input file" -- --help
expect "--help names exit code 3" 0 nonempty "3 the physics or the numerics failed" -- --help
expect "optimize --help exits 0 with exit codes" 0 nonempty "Exit codes" -- optimize --help
expect "simulate --help exits 0 with exit codes" 0 nonempty "Exit codes" -- simulate --help
expect "--version exits 0" 0 nonempty "" -- --version
expect "optimize paper.json exits 0" 0 nonempty '"case_count": 3' -- optimize "$root/configs/paper.json"

# 2: bad usage.
expect "no subcommand exits 2" 2 empty "" --
expect "unknown subcommand exits 2" 2 empty "" -- frobnicate
expect "unknown subcommand is named" 2 empty "frobnicate" -- frobnicate
expect "unknown option exits 2" 2 empty "--bogus" -- optimize --bogus
expect "unknown top-level option exits 2" 2 empty "--bogus" -- --bogus optimize
expect "bad --format exits 2" 2 empty "" -- optimize --format yaml
expect "bad --strategy exits 2" 2 empty "" -- simulate --strategy constant-thrust
expect "non-numeric --mass-flow exits 2" 2 empty "" -- simulate --strategy constant-mdot --mass-flow abc
expect "negative --mass-flow exits 2" 2 empty "" -- simulate --strategy constant-mdot --mass-flow -1
expect "--q with constant-mdot exits 2" 2 empty "--q applies to --strategy constant-q only" -- simulate --strategy constant-mdot --q 300
expect "bad --q-bounds exits 2" 2 empty "--q-bounds" -- optimize --q-bounds 5:1
expect "two spec files exit 2" 2 empty "" -- optimize "$root/configs/paper.json" "$root/configs/paper.json"
expect "--set without value exits 2" 2 empty "" -- optimize --set

# 2: bad spec.
expect "missing spec file exits 2" 2 empty "no such file" -- optimize "$work/none.json"
expect "bad --set exits 2" 2 empty "--set vehicle.nope=3" -- optimize --set vehicle.nope=3
expect "--intervals 1 exits 2" 2 empty "/solver/intervals" -- simulate --intervals 1

# 3: valid input, but the physics or numerics fail.
expect "thrust below weight exits 3" 3 empty "" -- simulate --fail-fast --strategy constant-mdot --mass-flow 0.1
expect "thrust below weight is explained" 3 empty "thrust below weight" -- simulate --fail-fast --strategy constant-mdot --mass-flow 0.1
expect "constant-q without drag exits 3" 3 empty "" -- simulate --fail-fast --strategy constant-q --set vehicle.drag_coefficient=0
expect "constant-q without drag names the case" 3 empty "case 0" -- simulate --fail-fast --strategy constant-q --set vehicle.drag_coefficient=0
expect "curve --fail-fast without drag exits 3" 3 empty "case 0" -- curve --fail-fast --strategy constant-q --set vehicle.drag_coefficient=0
expect "optimize --fail-fast without drag exits 3" 3 empty "" -- optimize --fail-fast --set vehicle.drag_coefficient=0

# 4: some cases failed; every case is in the output, the failed ones marked.
expect "optimize without drag exits 4" 4 nonempty '"status": "failed"' -- optimize --set vehicle.drag_coefficient=0
expect "simulate below the weight exits 4, the cases marked" 4 nonempty ',failed,' -- simulate --strategy constant-mdot --mass-flow 0.1
expect "simulate JSON without drag exits 4" 4 nonempty '"status": "failed"' -- simulate --format json --set vehicle.drag_coefficient=0
expect "curve without drag exits 4, the cases marked" 4 nonempty ',failed,' -- curve --set vehicle.drag_coefficient=0
expect "optimize without drag says how many failed" 4 nonempty "3 of 3 cases failed (first: case 0" -- optimize --set vehicle.drag_coefficient=0

echo "$passed passed, $failed failed"
if [[ $failed -ne 0 ]]; then
  echo "failed: ${failures[*]}"
  exit 1
fi
exit 0
