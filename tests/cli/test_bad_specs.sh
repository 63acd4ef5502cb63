#!/usr/bin/env bash
# The corpus of bad specs (tests/bad_specs): every entry must be refused as bad input.
#
#   bash test_bad_specs.sh /path/to/apogee /path/to/source_root
#
# An entry is NAME.expect (one line: a fragment of the message) beside its input NAME.json (or
# NAME.<ext>), and optionally NAME.args (extra CLI arguments, one per line). For each entry
# `apogee optimize INPUT ARGS...` must exit 2, print nothing on stdout, and begin stderr with
# `apogee: error: INPUT: FRAGMENT` (the fragment at the head of the message, after the file it
# names; a fragment that begins with a JSON pointer so pins the pointer exactly, as in
# SOURCE: /pointer: [value V: ]rule, docs/reference/errors.md), or, for a fragment that begins
# with the option it comes from (`--set PATH=V: `, `--unset PATH: `), with
# `apogee: error: FRAGMENT`. Also: a missing file, a directory, an endless or too large file,
# an I/O error, a symlink loop, a too long name and a path through a file given as the spec
# (their fragments anywhere on stderr).
set -u

apogee=${1:?usage: test_bad_specs.sh APOGEE SOURCE_ROOT}
root=${2:?usage: test_bad_specs.sh APOGEE SOURCE_ROOT}
corpus="$root/tests/bad_specs"

if [[ ! -x "$apogee" ]]; then
  echo "SKIP: $apogee is not an executable"
  exit 77
fi
if [[ ! -d "$corpus" ]]; then
  echo "FAIL: no corpus at $corpus"
  exit 1
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/apogee-bad-specs.XXXXXX")
trap 'rm -rf "$work"' EXIT

passed=0
failed=0
failures=()

# check NAME EXPECTED_FRAGMENT HEAD ARGS...: runs `apogee optimize ARGS...` and checks the
# outcome; HEAD not empty: the first line of stderr must begin with it.
check() {
  local name=$1 fragment=$2 head=$3
  shift 3
  local out="$work/stdout" err="$work/stderr" rc problems=()
  timeout 60 "$apogee" optimize "$@" >"$out" 2>"$err" </dev/null
  rc=$?
  [[ $rc -eq 2 ]] || problems+=("exit code $rc, expected 2")
  [[ -s "$out" ]] && problems+=("stdout not empty ($(wc -c <"$out") bytes)")
  grep -qF -- "$fragment" "$err" || problems+=("stderr lacks the fragment")
  grep -q '^apogee: error: ' "$err" || problems+=("stderr lacks 'apogee: error: '")
  if [[ -n "$head" && "$(head -n 1 "$err")" != "$head"* ]]; then
    problems+=("stderr does not begin with: $head")
  fi
  if [[ ${#problems[@]} -eq 0 ]]; then
    passed=$((passed + 1))
    echo "ok   $name"
  else
    failed=$((failed + 1))
    failures+=("$name")
    echo "FAIL $name: $(IFS=';'; echo "${problems[*]}")"
    echo "     expected on stderr: $fragment"
    echo "     stderr: $(head -c 600 "$err")"
  fi
}

shopt -s nullglob
count=0
for expect in "$corpus"/*.expect; do
  name=$(basename "$expect" .expect)
  input=""
  for candidate in "$corpus/$name".*; do
    case "$candidate" in
      *.expect | *.args) ;;
      *) input=$candidate ;;
    esac
  done
  if [[ -z "$input" ]]; then
    failed=$((failed + 1))
    failures+=("$name")
    echo "FAIL $name: no input file beside $expect"
    continue
  fi
  fragment=$(head -n 1 "$expect")
  if [[ -z "$fragment" ]]; then
    failed=$((failed + 1))
    failures+=("$name")
    echo "FAIL $name: $expect is empty"
    continue
  fi
  args=()
  if [[ -f "$corpus/$name.args" ]]; then
    mapfile -t args <"$corpus/$name.args"
  fi
  case "$fragment" in
    --set\ * | --unset\ *) head="apogee: error: $fragment" ;;
    *) head="apogee: error: $input: $fragment" ;;
  esac
  check "$name" "$fragment" "$head" "$input" "${args[@]}"
  count=$((count + 1))
done

if [[ $count -lt 45 ]]; then
  failed=$((failed + 1))
  failures+=("corpus-size")
  echo "FAIL corpus-size: only $count entries in $corpus (at least 45 expected)"
fi

# Cases that cannot live in the corpus.
check missing_file "$work/no-such-spec.json: no such file" "" "$work/no-such-spec.json"
mkdir -p "$work/a-directory.json"
check directory "$work/a-directory.json: is a directory" "" "$work/a-directory.json"
# Root reads a mode-000 file; a write-only sysctl (mode 0200) refuses even root (as CI runs).
if [[ $(id -u) -ne 0 ]]; then
  cp "$root/configs/paper.json" "$work/unreadable.json"
  chmod 000 "$work/unreadable.json"
  check unreadable_file "$work/unreadable.json: cannot be read: permission denied" "" \
    "$work/unreadable.json"
else
  check unreadable_file "/proc/sys/vm/compact_memory: cannot be read: permission denied" "" \
    /proc/sys/vm/compact_memory
fi
# Each reason a file cannot be read is reported as it is, the file named (docs/dev/testing.md,
# "Hardening").
check endless_file "/dev/zero: larger than 16 MiB (16777216 bytes), the limit for a spec file" "" \
  /dev/zero
truncate -s 17M "$work/too-large.json"
check too_large_file "$work/too-large.json: larger than 16 MiB" "" "$work/too-large.json"
# The process's own memory at offset 0 is unmapped: reading it is an I/O error on Linux.
check io_error "/proc/self/mem: cannot be read: input/output error" "" /proc/self/mem
ln -s "$work/loop-b.json" "$work/loop-a.json"
ln -s "$work/loop-a.json" "$work/loop-b.json"
check symlink_loop "$work/loop-a.json: cannot be read: too many levels of symbolic links" "" \
  "$work/loop-a.json"
long_name=$(printf 'x%.0s' {1..300})
check name_too_long "cannot be read: file name too long" "" "$work/$long_name.json"
check not_a_directory "$work/too-large.json/spec.json: cannot be read: not a directory" "" \
  "$work/too-large.json/spec.json"

echo "$passed passed, $failed failed"
if [[ $failed -ne 0 ]]; then
  echo "failed: ${failures[*]}"
  exit 1
fi
exit 0
