#!/usr/bin/env bash
# `-o FILE` writes atomically: a good run creates FILE; a run that fails (bad spec, or a failure
# after the output was opened) leaves the previous FILE byte-identical and no `.FILE.tmp-*`
# behind; `-o DIRECTORY` is refused with exit 2.
#
#   bash test_output_safety.sh /path/to/apogee /path/to/source_root
set -u

apogee=${1:?usage: test_output_safety.sh APOGEE SOURCE_ROOT}
root=${2:?usage: test_output_safety.sh APOGEE SOURCE_ROOT}
if [[ ! -x "$apogee" ]]; then
  echo "SKIP: $apogee is not an executable"
  exit 77
fi
apogee=$(cd "$(dirname "$apogee")" && pwd)/$(basename "$apogee")  # the tests cd

work=$(mktemp -d "${TMPDIR:-/tmp}/apogee-output-safety.XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1

passed=0
failed=0
failures=()
pass() {
  passed=$((passed + 1))
  echo "ok   $1"
}
fail() {
  failed=$((failed + 1))
  failures+=("$1")
  echo "FAIL $1: $2"
}
# no_temp_files NAME: no temporary file of the atomic writer is left in the folder.
no_temp_files() {
  local left
  left=$(find "$work" -maxdepth 2 -name '.*.tmp-*' | head -n 5)
  if [[ -z "$left" ]]; then
    pass "$1: no temporary files left"
  else
    fail "$1" "temporary files left: $left"
  fi
}
# run RC_VAR ARGS...: runs apogee, stdout to $work/stdout, stderr to $work/stderr.
run() {
  timeout 120 "$apogee" "$@" >"$work/stdout" 2>"$work/stderr" </dev/null
}

printf '{"vehicle": {"dry_mass_kg": 0}}\n' >"$work/bad.json"

# 1. A good run creates the file, identical to what stdout would carry.
run optimize -o out.json
rc=$?
if [[ $rc -eq 0 && -s out.json && ! -s "$work/stdout" ]]; then
  pass "good run creates out.json"
else
  fail "good run creates out.json" "exit $rc, out.json $(test -s out.json && echo present || echo missing), stdout $(wc -c <"$work/stdout") bytes; stderr: $(head -c 300 "$work/stderr")"
fi
run optimize
if cmp -s out.json "$work/stdout"; then
  pass "out.json equals the stdout output"
else
  fail "out.json equals the stdout output" "they differ"
fi
if [[ ! -s out.json ]]; then
  echo "$passed passed, $failed failed (no good output to protect: the other checks need it)"
  exit 1
fi
cp out.json reference.json
no_temp_files "good run"

# 2. A bad spec: exit 2, the previous out.json untouched.
run optimize "$work/bad.json" -o out.json
rc=$?
if [[ $rc -eq 2 ]]; then pass "bad spec with -o exits 2"; else fail "bad spec with -o exits 2" "exit $rc"; fi
if [[ ! -s "$work/stdout" ]] && grep -q '^apogee: error: ' "$work/stderr"; then
  pass "bad spec with -o: message on stderr only"
else
  fail "bad spec with -o: message on stderr only" "stdout $(wc -c <"$work/stdout") bytes; stderr: $(head -c 300 "$work/stderr")"
fi
if cmp -s out.json reference.json; then
  pass "bad spec leaves out.json byte-identical"
else
  fail "bad spec leaves out.json byte-identical" "out.json changed or removed"
fi
no_temp_files "bad spec"

# 3. A bad --set, and a bad option value after the spec was read.
run optimize --set vehicle.nope=3 -o out.json
rc=$?
if [[ $rc -eq 2 ]] && cmp -s out.json reference.json; then
  pass "bad --set leaves out.json byte-identical"
else
  fail "bad --set leaves out.json byte-identical" "exit $rc"
fi
run optimize --q-bounds 5:1 -o out.json
rc=$?
if [[ $rc -eq 2 ]] && cmp -s out.json reference.json; then
  pass "bad --q-bounds leaves out.json byte-identical"
else
  fail "bad --q-bounds leaves out.json byte-identical" "exit $rc"
fi
no_temp_files "bad options"

# 4. A failure after the output was opened and partly written (case 1 of 2 cannot be solved):
#    exit 3, the previous file untouched, no temporary file left.
cp reference.json partial.jsonl
run optimize --fail-fast --format jsonl --set vehicle.drag_coefficient=0.9,0 -o partial.jsonl
rc=$?
if [[ $rc -eq 3 ]]; then pass "failure mid-run exits 3"; else fail "failure mid-run exits 3" "exit $rc; stderr: $(head -c 300 "$work/stderr")"; fi
if cmp -s partial.jsonl reference.json; then
  pass "failure mid-run leaves the previous file byte-identical"
else
  fail "failure mid-run leaves the previous file byte-identical" "partial.jsonl changed"
fi
run simulate --strategy constant-mdot --mass-flow 0.1 -o out.json
rc=$?
if [[ $rc -eq 3 ]] && cmp -s out.json reference.json; then
  pass "simulate failure leaves out.json byte-identical"
else
  fail "simulate failure leaves out.json byte-identical" "exit $rc"
fi
no_temp_files "failure mid-run"

# 5. A failed run does not create a file that did not exist.
run optimize "$work/bad.json" -o never.json
if [[ ! -e never.json ]]; then
  pass "failed run creates no file"
else
  fail "failed run creates no file" "never.json exists"
fi

# 6. -o to a directory, or into a folder that does not exist: exit 2, message on stderr.
mkdir -p "$work/folder"
run optimize -o "$work/folder"
rc=$?
if [[ $rc -eq 2 && ! -s "$work/stdout" ]] && grep -qF "is a directory" "$work/stderr"; then
  pass "-o DIRECTORY exits 2"
else
  fail "-o DIRECTORY exits 2" "exit $rc; stderr: $(head -c 300 "$work/stderr")"
fi
if [[ -z $(ls -A "$work/folder") ]]; then
  pass "-o DIRECTORY leaves the directory empty"
else
  fail "-o DIRECTORY leaves the directory empty" "$(ls -A "$work/folder")"
fi
run optimize -o "$work/no/such/folder/out.json"
rc=$?
if [[ $rc -eq 2 && ! -s "$work/stdout" ]] && grep -q '^apogee: ' "$work/stderr"; then
  pass "-o into a missing folder exits 2"
else
  fail "-o into a missing folder exits 2" "exit $rc; stderr: $(head -c 300 "$work/stderr")"
fi

# 7. A later good run replaces the file.
run optimize --set vehicle.mass_ratio=5 -o out.json
rc=$?
if [[ $rc -eq 0 ]] && ! cmp -s out.json reference.json && grep -q '"case_count": 1' out.json; then
  pass "a later good run replaces out.json"
else
  fail "a later good run replaces out.json" "exit $rc"
fi
no_temp_files "final"

echo "$passed passed, $failed failed"
if [[ $failed -ne 0 ]]; then
  echo "failed: ${failures[*]}"
  exit 1
fi
exit 0
