#!/usr/bin/env bash
# `-o FILE` writes atomically: a good run creates FILE; a run that fails (bad spec, or a failure
# after the output was opened) leaves the previous FILE byte-identical and no `.FILE.tmp-*`
# behind; `-o DIRECTORY` is refused with exit 2. An interrupted run (SIGINT, SIGTERM, SIGHUP)
# leaves no temporary file and exits 128 + N; a write error (/dev/full, a closed stdout) is exit 3
# with its reason; `-o LINK` writes through the symlink; a replaced file keeps its mode; out of
# memory is exit 3 "out of memory".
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
run simulate --strategy constant-mdot --mass-flow 0.1 --fail-fast -o out.json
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

# 8. Interrupted by a signal while the temporary file is being written: no temporary file is left,
#    the previous file is untouched, the exit status is 128 + N (docs/dev/testing.md, "Hardening").
set -m  # job control: without it a background job of a script ignores SIGINT
big=(optimize --set vehicle.mass_ratio=2:10:0.0005 --max-cases 100000 --threads 1 --quiet)
for sig in INT TERM HUP; do
  cp reference.json big.json
  "$apogee" "${big[@]}" -o big.json >"$work/stdout" 2>"$work/stderr" </dev/null &
  pid=$!
  for _ in $(seq 50); do  # until the temporary file exists (at most 10 s), then about 1 s more
    [[ -n $(find "$work" -maxdepth 1 -name '.big.json.tmp-*') ]] && break
    sleep 0.2
  done
  sleep 1
  size=$(find "$work" -maxdepth 1 -name '.big.json.tmp-*' -printf '%s' | head -c 20)
  kill -"$sig" "$pid"
  wait "$pid"
  rc=$?
  expected=$((128 + $(kill -l "$sig")))
  if [[ $rc -eq $expected ]]; then
    pass "SIG$sig during a sweep with -o exits $expected (temporary file of ${size:-?} bytes)"
  else
    fail "SIG$sig during a sweep with -o exits $expected" "exit $rc; stderr: $(head -c 300 "$work/stderr")"
  fi
  if cmp -s big.json reference.json; then
    pass "SIG$sig leaves the previous file byte-identical"
  else
    fail "SIG$sig leaves the previous file byte-identical" "big.json changed"
  fi
  no_temp_files "SIG$sig"
done
set +m
rm -f big.json

# 9. Write errors are failures (exit 3) with their reason, never a silent exit 0: a full disk
#    (/dev/full), a closed standard output, small outputs (still in stdio's buffer) and large ones.
# expect_write_error NAME MESSAGE STDOUT COMMAND...: runs COMMAND with stdout to the file STDOUT
#    (or closed: "-"), stderr to $work/stderr; exit 3 and MESSAGE on stderr.
expect_write_error() {
  local name=$1 message=$2 target=$3 rc
  shift 3
  if [[ $target == - ]]; then
    "$@" >&- 2>"$work/stderr" </dev/null
  else
    "$@" >"$target" 2>"$work/stderr" </dev/null
  fi
  rc=$?
  if [[ $rc -eq 3 ]] && grep -qF "$message" "$work/stderr"; then
    pass "$name: exit 3, \"$message\""
  else
    fail "$name" "exit $rc; stderr: $(head -c 300 "$work/stderr")"
  fi
}
full="apogee: failed: cannot write standard output: No space left on device"
closed="apogee: failed: cannot write standard output: Bad file descriptor"
small=(optimize --set vehicle.mass_ratio=4 --format csv)
large=(simulate --set vehicle.mass_ratio=2:10:1 --coast-points 2000 --format csv)  # 3.7 MB
if [[ -w /dev/full ]]; then
  expect_write_error "small output > /dev/full" "$full" /dev/full timeout 120 "$apogee" "${small[@]}"
  expect_write_error "large output > /dev/full" "$full" /dev/full timeout 120 "$apogee" "${large[@]}"
  expect_write_error "--version > /dev/full" "apogee: failed: cannot write standard output" \
    /dev/full timeout 120 "$apogee" --version
  expect_write_error "-o /dev/full names the path" \
    "apogee: failed: /dev/full: cannot write: No space left on device" \
    "$work/stdout" timeout 120 "$apogee" "${small[@]}" -o /dev/full
else
  echo "note: no /dev/full; the full-disk checks are not run"
fi
expect_write_error "small output, stdout closed" "$closed" - timeout 120 "$apogee" "${small[@]}"
expect_write_error "large output, stdout closed" "$closed" - timeout 120 "$apogee" "${large[@]}"
expect_write_error "--help, stdout closed" "apogee: failed: cannot write standard output" \
  - timeout 120 "$apogee" --help
# With -o, a closed stdout does not matter (and the output file cannot land on descriptor 1).
timeout 120 "$apogee" optimize -o closed.json >&- 2>"$work/stderr" </dev/null
rc=$?
if [[ $rc -eq 0 ]] && cmp -s closed.json reference.json; then
  pass "-o FILE with stdout closed writes FILE"
else
  fail "-o FILE with stdout closed writes FILE" "exit $rc; stderr: $(head -c 300 "$work/stderr")"
fi
no_temp_files "write errors"

# 10. -o onto a symlink writes through it (the target is replaced atomically in its own folder,
#     the link stays); a replaced file keeps its mode; a symlink loop is refused (exit 2).
mkdir -p "$work/data"
cp reference.json data/real.json
ln -s data/real.json link.json
run optimize --set vehicle.mass_ratio=5 -o link.json
rc=$?
if [[ $rc -eq 0 && -L link.json ]] && grep -q '"case_count": 1' data/real.json; then
  pass "-o LINK writes through the symlink"
else
  fail "-o LINK writes through the symlink" "exit $rc, link.json $(test -L link.json && echo 'still a link' || echo 'replaced')"
fi
no_temp_files "-o LINK"
cp reference.json private.json
chmod 600 private.json
run optimize --set vehicle.mass_ratio=5 -o private.json
rc=$?
mode=$(stat -c %a private.json)
if [[ $rc -eq 0 && $mode == 600 ]] && grep -q '"case_count": 1' private.json; then
  pass "a replaced 0600 file stays 0600"
else
  fail "a replaced 0600 file stays 0600" "exit $rc, mode $mode"
fi
chmod 640 data/real.json
run optimize -o link.json
mode=$(stat -c %a data/real.json)
if [[ $mode == 640 ]]; then pass "a symlink's target keeps its mode"; else fail "a symlink's target keeps its mode" "mode $mode"; fi
(umask 027 && timeout 120 "$apogee" optimize -o fresh.json 2>"$work/stderr")
mode=$(stat -c %a fresh.json 2>/dev/null)
if [[ $mode == 640 ]]; then pass "a new file gets the umask's mode"; else fail "a new file gets the umask's mode" "mode $mode"; fi
ln -s loop1 loop2
ln -s loop2 loop1
run optimize -o loop1
rc=$?
if [[ $rc -eq 2 ]] && grep -qF "loop1: too many levels of symbolic links" "$work/stderr"; then
  pass "-o onto a symlink loop exits 2 and says so"
else
  fail "-o onto a symlink loop exits 2 and says so" "exit $rc; stderr: $(head -c 300 "$work/stderr")"
fi
no_temp_files "symlinks and modes"

# 11. simulate and curve stream their JSON case by case (like optimize): a 501-case sweep of 65 MB
#     runs in 150 MB of address space (the whole document in memory took ~8x its text). Out of
#     memory (a virtual memory limit; here one case of a million rows) is exit 3 "out of
#     memory", not an abort, and leaves no temporary file.
# A sanitized binary (scripts/test --sanitize, --tsan) reserves terabytes of address space for
# its shadow memory and cannot start under ulimit -v: the check needs the plain build.
sanitized=0
# g++ links the sanitizers' runtimes as shared libraries, clang (scripts/sanitizer-build) into
# the binary: either is found.
ldd "$apogee" 2>/dev/null | grep -qE 'lib(a|t|ub)san' && sanitized=1
grep -qaE '__(a|t)san_init' "$apogee" && sanitized=1
((sanitized)) && echo "note: $apogee is sanitized; the memory checks are not run"
if ((sanitized == 0)); then
  (ulimit -v 150000 && timeout 120 "$apogee" simulate --coast-points 500 \
     --set vehicle.mass_ratio=2:10:0.016 --format json -o stream.json >"$work/stdout" \
     2>"$work/stderr" </dev/null)
  rc=$?
  if [[ $rc -eq 0 ]] && [[ $(grep -c '"case": ' stream.json) -eq 501 ]] &&
     [[ "$(tail -c 4 stream.json | od -An -c | tr -d ' ')" == ']\n}\n' ]]; then
    pass "simulate streams 501 cases in 150 MB"
  else
    fail "simulate streams 501 cases in 150 MB" "exit $rc; stderr: $(head -c 300 "$work/stderr")"
  fi
  rm -f stream.json
fi
((sanitized)) || for cmd in "simulate --coast-points 1000000" "curve --phi=-50:50:0.00005"; do
  # shellcheck disable=SC2086
  (ulimit -v 400000 && timeout 120 "$apogee" $cmd --set vehicle.mass_ratio=4 --format json \
     -o oom.json >"$work/stdout" 2>"$work/stderr" </dev/null)
  rc=$?
  name="${cmd%% *} out of memory"
  if [[ $rc -eq 3 ]] && grep -qx "apogee: failed: out of memory" "$work/stderr"; then
    pass "$name: exit 3, \"out of memory\""
  else
    fail "$name" "exit $rc; stderr: $(head -c 300 "$work/stderr")"
  fi
  no_temp_files "$name"
done
rm -f oom.json

echo "$passed passed, $failed failed"
if [[ $failed -ne 0 ]]; then
  echo "failed: ${failures[*]}"
  exit 1
fi
exit 0
