# Sourced by CLI tests (not a test itself): `refused NAME FRAGMENT ARGS...` runs `$APOGEE ARGS`
# and passes when it exits 2, prints nothing on stdout and FRAGMENT on stderr (the input errors
# of docs/reference/errors.md). Needs APOGEE, WORK and the script's fail and ok.
refused() {
  local name=$1 fragment=$2
  shift 2
  "$APOGEE" "$@" >"$WORK/out" 2>"$WORK/err" </dev/null
  local rc=$?
  if [ $rc -ne 2 ]; then
    fail "$name: exit $rc, expected 2 ($(head -c 300 "$WORK/err"))"
  elif [ -s "$WORK/out" ]; then
    fail "$name: stdout not empty"
  elif ! grep -qF -- "$fragment" "$WORK/err"; then
    fail "$name: stderr lacks [$fragment]: $(head -c 400 "$WORK/err")"
  else
    ok "$name"
  fi
}
