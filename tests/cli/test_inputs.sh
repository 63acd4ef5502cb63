#!/usr/bin/env bash
# Where a spec and compare's inputs come from (docs/reference/spec.md, docs/dev/testing.md
# "Hardening"):
# - a NUL byte anywhere is refused (the JSON lexer would stop there and ignore the rest), for
#   specs and for compare's inputs, naming the file and the byte offset;
# - the size limits (16 MiB for a spec, 64 MiB for a compare input) end /dev/zero quickly, while
#   FIFOs and process substitution keep working;
# - each reason a file cannot be read is reported as it is, the file named, its name cut;
# - "-" reads the spec from standard input: the same bytes give the same output (meta.spec is
#   "(standard input)");
# - --unset PATH and --set PATH=null remove a key before validation;
# - range values are the decimal grid values (0.1:0.4:0.1 prints 0.1, 0.2, 0.3, 0.4).
# Usage: bash test_inputs.sh /path/to/apogee /path/to/source_root
# Exit 0: pass; non-zero: fail; 77: skipped.
set -u

APOGEE=${1:?usage: test_inputs.sh APOGEE SOURCE_ROOT}
ROOT=${2:?usage: test_inputs.sh APOGEE SOURCE_ROOT}
[ -x "$APOGEE" ] || { echo "SKIP: $APOGEE is not executable"; exit 77; }
APOGEE=$(cd "$(dirname "$APOGEE")" && pwd)/$(basename "$APOGEE")
ROOT=$(cd "$ROOT" && pwd)
command -v python3 >/dev/null || { echo "SKIP: python3 is needed to read the output"; exit 77; }

WORK=$(mktemp -d "${TMPDIR:-/tmp}/apogee-inputs.XXXXXX") || exit 1
trap 'rm -rf "$WORK"' EXIT
cd "$WORK" || exit 1
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
ok() { echo "ok: $*"; }
PAPER=$ROOT/configs/paper.json
one=(--strategy constant-q,constant-mdot)

# expect_refused NAME FRAGMENT CMD...: CMD exits 2 within 20 s, stdout empty, FRAGMENT on stderr.
expect_refused() {
  local name=$1 fragment=$2
  shift 2
  timeout 20 "$@" >out 2>err </dev/null
  local rc=$?
  if [ $rc -eq 2 ] && [ ! -s out ] && grep -qF -- "$fragment" err; then
    ok "$name"
  else
    fail "$name: exit $rc, stdout $(wc -c <out) bytes, stderr: $(head -c 400 err)"
  fi
}

# ---- NUL bytes -------------------------------------------------------------------------------
size=$(wc -c <"$PAPER")
{ cat "$PAPER"; printf '\0{"vehicle": 1}'; } >nul-spec.json
expect_refused "spec: NUL then a second spec" \
  "nul-spec.json: a NUL byte at byte offset $size: a spec is JSON text" \
  "$APOGEE" optimize nul-spec.json
"$APOGEE" optimize "${one[@]}" --set vehicle.mass_ratio=4 -o a.json 2>/dev/null || fail "optimize"
"$APOGEE" optimize "${one[@]}" --set vehicle.mass_ratio=4 --format csv -o a.csv 2>/dev/null
for f in a.json a.csv; do
  { cat "$f"; printf '\0'; cat "$f"; } >"nul-$f"
  expect_refused "compare: NUL in $f" \
    "nul-$f: a NUL byte at byte offset $(wc -c <"$f"): an apogee output is text" \
    "$APOGEE" compare "$f" "nul-$f"
  expect_refused "compare: NUL in the expected $f" "nul-$f: a NUL byte" \
    "$APOGEE" compare "nul-$f" "$f"
done
expect_refused "spec from stdin with a NUL" "(standard input): a NUL byte at byte offset $size" \
  bash -c '"$1" optimize - <"$2"' _ "$APOGEE" nul-spec.json

# ---- size limits, FIFOs, unreadable files --------------------------------------------------
expect_refused "spec: /dev/zero" "/dev/zero: larger than 16 MiB (16777216 bytes), the limit" \
  "$APOGEE" optimize /dev/zero
expect_refused "compare: /dev/zero" "/dev/zero: larger than 64 MiB (67108864 bytes), the limit" \
  "$APOGEE" compare a.json /dev/zero
expect_refused "spec: endless stdin" "(standard input): larger than 16 MiB" \
  bash -c '"$1" optimize - </dev/zero' _ "$APOGEE"
"$APOGEE" optimize "$PAPER" >file.json 2>/dev/null
"$APOGEE" optimize <(cat "$PAPER") >fifo.json 2>err
[ $? -eq 0 ] && ok "process substitution reads" || fail "process substitution: $(cat err)"
mkfifo spec.fifo
timeout 20 bash -c 'cat "$1" >"$2"' _ "$PAPER" spec.fifo &  # the open waits for a reader
"$APOGEE" optimize spec.fifo >named-fifo.json 2>err
[ $? -eq 0 ] && ok "a named FIFO reads" || fail "named FIFO: $(cat err)"
wait
# The same cases whatever the path: only meta.spec differs.
python3 - file.json fifo.json named-fifo.json <<'PY' && ok "FIFOs give the file's output" \
  || fail "FIFO output differs from the file's"
import json, sys
docs = [json.load(open(p)) for p in sys.argv[1:]]
for d in docs:
    d["meta"].pop("spec")
assert all(d == docs[0] for d in docs[1:])
PY
"$APOGEE" compare a.json <(cat a.json) >/dev/null 2>err
[ $? -eq 0 ] && ok "compare reads process substitution" || fail "compare <(...): $(cat err)"
if [ -r /proc/self/mem ]; then
  expect_refused "I/O error" "/proc/self/mem: cannot be read: input/output error" \
    "$APOGEE" optimize /proc/self/mem
  expect_refused "compare: I/O error" "/proc/self/mem: cannot be read: input/output error" \
    "$APOGEE" compare /proc/self/mem a.json
fi
ln -s loop-b.json loop-a.json
ln -s loop-a.json loop-b.json
expect_refused "symlink loop" "loop-a.json: cannot be read: too many levels of symbolic links" \
  "$APOGEE" optimize loop-a.json
expect_refused "compare: symlink loop" "loop-a.json: cannot be read: too many levels" \
  "$APOGEE" compare a.json loop-a.json
expect_refused "missing file" "no-such.json: no such file" "$APOGEE" optimize no-such.json
# A 100 000-character name (argv holds at most 128 KiB per argument): refused, echoed cut.
long=$(printf 'n%.0s' $(seq 100000))
expect_refused "name too long" "nnn...: cannot be read: file name too long" \
  "$APOGEE" optimize "$long.json"
[ "$(wc -c <err)" -lt 300 ] && ok "a long name is cut in the message" \
  || fail "the message is $(wc -c <err) bytes"
expect_refused "compare: name too long" "...: cannot be read: file name too long" \
  "$APOGEE" compare a.json "$long.json"

# ---- "-": the spec from standard input -----------------------------------------------------
"$APOGEE" optimize - --format csv <"$PAPER" >stdin.csv 2>err || fail "stdin csv: $(cat err)"
"$APOGEE" optimize "$PAPER" --format csv >file.csv 2>/dev/null
cmp -s stdin.csv file.csv && ok "stdin gives the file's CSV byte for byte" || fail "stdin CSV differs"
cat "$PAPER" | "$APOGEE" optimize - >stdin.json 2>err || fail "stdin json: $(cat err)"
python3 - file.json stdin.json <<'PY' && ok "stdin gives the file's JSON, meta.spec \"(standard input)\"" \
  || fail "stdin JSON"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
assert b["meta"]["spec"] == "(standard input)", b["meta"]["spec"]
a["meta"].pop("spec"); b["meta"].pop("spec")
assert a == b
PY
sed 's/"mass_ratio": \[4, 6, 8\]/"mass_ratio": [4, 0.5]/' "$PAPER" >bad.json
expect_refused "a bad spec on stdin is named" \
  "(standard input): /vehicle/mass_ratio/1: value 0.5: mass_ratio must be > 1" \
  bash -c '"$1" optimize - <"$2"' _ "$APOGEE" bad.json
"$APOGEE" simulate - --set vehicle.mass_ratio=4 --summary <"$PAPER" >/dev/null 2>err \
  && ok "simulate reads stdin" || fail "simulate -: $(cat err)"

# ---- --unset and --set PATH=null ------------------------------------------------------------
cat >propellant.json <<'EOF'
{ "vehicle": { "dry_mass_kg": 200, "propellant_mass_kg": 600, "diameter_m": 0.3,
               "drag_coefficient": 0.9 },
  "engine": { "chamber_temperature_K": 2500, "chamber_pressure_atm": 100 },
  "atmosphere": { "temperature_K": 300, "pressure_atm": 1 } }
EOF
sed 's/"propellant_mass_kg": 600/"mass_ratio": 4/' propellant.json >ratio.json
"$APOGEE" optimize ratio.json "${one[@]}" --format csv >ratio.csv 2>/dev/null
expect_refused "--set on a spec that gives the other alternative" "give exactly one of" \
  "$APOGEE" optimize propellant.json --set vehicle.mass_ratio=4
for removal in "--unset vehicle.propellant_mass_kg" "--set vehicle.propellant_mass_kg=null"; do
  # shellcheck disable=SC2086
  "$APOGEE" optimize propellant.json $removal --set vehicle.mass_ratio=4 "${one[@]}" \
    --format csv >removed.csv 2>err
  if [ $? -eq 0 ] && cmp -s removed.csv ratio.csv; then
    ok "$removal then --set vehicle.mass_ratio=4 is the mass-ratio spec"
  else
    fail "$removal: $(cat err)"
  fi
done
"$APOGEE" optimize propellant.json --unset vehicle.propellant_mass_kg --set vehicle.mass_ratio=4 \
  "${one[@]}" >removed.json 2>/dev/null
python3 - removed.json <<'PY' && ok "the resolved spec has no removed key" || fail "resolved_spec"
import json, sys
v = json.load(open(sys.argv[1]))["meta"]["resolved_spec"]["vehicle"]
assert "propellant_mass_kg" not in v and v["mass_ratio"] == 4, v
PY
expect_refused "--unset a key not in the spec" \
  "--unset vehicle.mass_ratio: /vehicle/mass_ratio: the spec has no such key, nothing to remove" \
  "$APOGEE" optimize propellant.json --unset vehicle.mass_ratio
expect_refused "--unset a misspelt key" \
  "--unset vehicle.propelant_mass_kg: /vehicle/propelant_mass_kg: unknown key; did you mean \"vehicle.propellant_mass_kg\"?" \
  "$APOGEE" optimize propellant.json --unset vehicle.propelant_mass_kg
expect_refused "--set PATH=null of a key not in the spec" \
  "--set vehicle.mass_ratio=null: /vehicle/mass_ratio: the spec has no such key" \
  "$APOGEE" optimize propellant.json --set vehicle.mass_ratio=null
"$APOGEE" optimize --unset gravity_m_s2 "${one[@]}" --set vehicle.mass_ratio=4 --format csv \
  >unset-default.csv 2>err && "$APOGEE" optimize "${one[@]}" --set vehicle.mass_ratio=4 \
  --format csv >default.csv 2>/dev/null && cmp -s unset-default.csv default.csv \
  && ok "--unset of a defaulted key on the embedded spec: the default applies" \
  || fail "--unset gravity_m_s2: $(cat err)"

# ---- range values as written ---------------------------------------------------------------
"$APOGEE" optimize "${one[@]}" --set vehicle.mass_ratio=4 \
  --set vehicle.drag_coefficient=0.1:0.4:0.1 >set-range.json 2>err || fail "--set range: $(cat err)"
sed 's/"drag_coefficient": 0.9/"drag_coefficient": {"from": 0.1, "to": 0.4, "step": 0.1}/; s/"mass_ratio": \[4, 6, 8\]/"mass_ratio": 4/' \
  "$PAPER" >range.json
"$APOGEE" optimize range.json "${one[@]}" >spec-range.json 2>err || fail "spec range: $(cat err)"
for f in set-range.json spec-range.json; do
  grep -q '"vehicle.drag_coefficient": 0.30000000000000004' "$f" \
    && fail "$f prints 0.30000000000000004"
  python3 - "$f" <<'PY' && ok "$f: parameters 0.1, 0.2, 0.3, 0.4" || fail "$f: parameters"
import json, sys
cases = json.load(open(sys.argv[1]))["cases"]
text = [json.dumps(c["parameters"]["vehicle.drag_coefficient"]) for c in cases]
assert text == ["0.1", "0.2", "0.3", "0.4"], text
PY
done
"$APOGEE" optimize "${one[@]}" --set vehicle.mass_ratio=4 --set vehicle.drag_coefficient=0.1:0.4:0.1 \
  --format csv 2>/dev/null | cut -d, -f2 | sort -u | tr '\n' ' ' | grep -qx '0.1 0.2 0.3 0.4 vehicle.drag_coefficient ' \
  && ok "CSV prints 0.1 0.2 0.3 0.4" || fail "CSV range values"
# The count rule is unchanged: `to` included when it falls on the grid, not when it does not.
"$APOGEE" optimize "${one[@]}" --set vehicle.mass_ratio=4 --set vehicle.drag_coefficient=0.1:0.45:0.1 \
  --format csv 2>/dev/null | cut -d, -f2 | sort -u | tr '\n' ' ' | grep -qx '0.1 0.2 0.3 0.4 vehicle.drag_coefficient ' \
  && ok "0.1:0.45:0.1 stops at 0.4" || fail "0.1:0.45:0.1"

echo "$failures failure(s)"
[ "$failures" -eq 0 ]
