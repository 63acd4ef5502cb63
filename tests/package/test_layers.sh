#!/usr/bin/env bash
# The layers of the library (docs/dev/architecture.md) are enforced by the build: each layer
# compiles against an include tree ($BUILD/layers/LAYER) that holds its own headers and those of the
# layers below only. For each layer, a header of every layer below (and its own) compiles, and a
# header of the layer above does not. Usage: bash test_layers.sh BUILD_DIR SOURCE_ROOT CXX.
set -u
BUILD=${1:?usage: test_layers.sh BUILD_DIR SOURCE_ROOT CXX}
ROOT=${2:?usage: test_layers.sh BUILD_DIR SOURCE_ROOT CXX}
CXX=${3:?usage: test_layers.sh BUILD_DIR SOURCE_ROOT CXX}
layers=(core models paper solvers case io)
# One header of each layer (any would do: the tree links whole folders).
declare -A header=([core]=error [models]=paper_model [paper]=coast [solvers]=adaptive_flight
                   [case]=case_solver [io]=report)
failures=0
compiles() { # compiles LAYER HEADER_LAYER: 0 if a file including that header compiles
  echo "#include \"apogee/$2/${header[$2]}.hpp\"" |
    "$CXX" -std=c++20 -fsyntax-only -x c++ - -I"$BUILD/layers/$1" -I"$BUILD/generated" \
      -I/usr/include/eigen3 >/dev/null 2>&1
}
for ((i = 0; i < ${#layers[@]}; i++)); do
  layer=${layers[i]}
  [ -d "$BUILD/layers/$layer/apogee" ] || { echo "FAIL: no include tree for $layer"; exit 1; }
  for ((j = 0; j <= i; j++)); do
    if compiles "$layer" "${layers[j]}"; then echo "ok: $layer sees ${layers[j]}"
    else echo "FAIL: $layer cannot include ${layers[j]}"; failures=$((failures + 1)); fi
  done
  if ((i + 1 < ${#layers[@]})); then
    above=${layers[i + 1]}
    if compiles "$layer" "$above"; then
      echo "FAIL: $layer can include $above (an inverted include would build)"
      failures=$((failures + 1))
    else echo "ok: $layer cannot include $above"; fi
  fi
done
[ "$failures" -eq 0 ] || { echo "$failures layering check(s) failed"; exit 1; }
echo "PASS: every layer sees only itself and the layers below"
