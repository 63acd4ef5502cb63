#!/usr/bin/env bash
# Installs the build into a temporary prefix and builds tests/package/consumer against it with
# find_package(apogee), then runs the consumer (the paper's optimum through the installed
# library). Usage: bash test_install.sh BUILD_DIR SOURCE_ROOT. Exit 0: pass; 1: fail.
set -u
BUILD=${1:?usage: test_install.sh BUILD_DIR SOURCE_ROOT}
ROOT=${2:?usage: test_install.sh BUILD_DIR SOURCE_ROOT}
WORK=$(mktemp -d "${TMPDIR:-/tmp}/apogee-install.XXXXXX") || exit 1
trap 'rm -rf "$WORK"' EXIT
step() { # step NAME COMMAND...: runs it quietly, prints its log on failure
  if "${@:2}" >"$WORK/log" 2>&1; then echo "ok: $1"; else cat "$WORK/log"; echo "FAIL: $1"; exit 1; fi
}
step "install into a temporary prefix" cmake --install "$BUILD" --prefix "$WORK/prefix"
[ -f "$WORK/prefix/lib/cmake/apogee/apogeeConfig.cmake" ] || { echo "FAIL: no apogeeConfig.cmake"; exit 1; }
[ -x "$WORK/prefix/bin/apogee" ] || { echo "FAIL: no installed bin/apogee"; exit 1; }
step "configure the consumer with find_package(apogee)" \
  cmake -S "$ROOT/tests/package/consumer" -B "$WORK/consumer" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$WORK/prefix"
step "build the consumer" cmake --build "$WORK/consumer" -j2
step "run the consumer" "$WORK/consumer/consumer"
cat "$WORK/log"
step "the installed apogee runs" "$WORK/prefix/bin/apogee" optimize --set vehicle.mass_ratio=4 --format csv
echo "PASS: install and find_package(apogee)"
