#!/usr/bin/env bash
# The pinned numbers of tests/regression/ against independent references (test_regression.sh only
# proves that they are reproduced): re-optimisation at 1000 x tighter integrator tolerances, an
# independent RK4 flight of the pinned programs (exponential air), the general path against the
# paper model's closed-form / implicit / semi-analytic solvers (exponential air of scale height
# 1e18 m), COPS 3.0's published Goddard optimum, docs/theory/goddard.md's and
# docs/reference/models.md's numbers, and the inequalities an optimum must satisfy. Each check
# and its tolerance (justified in the comments) is in tests/cli/regression_reference.py; it prints
# what it compared.
# Usage: bash test_regression_reference.sh /path/to/apogee /path/to/source_root
# Exit 0: pass; non-zero: fail; 77: skipped (no python3, no binary, no regression cases).
set -u

APOGEE=${1:?usage: test_regression_reference.sh APOGEE SOURCE_ROOT}
ROOT=${2:?usage: test_regression_reference.sh APOGEE SOURCE_ROOT}
[ -x "$APOGEE" ] || { echo "SKIP: $APOGEE is not executable"; exit 77; }
command -v python3 >/dev/null || { echo "SKIP: no python3"; exit 77; }
for c in us1976 exponential cd_mach_nozzle goddard_cops thrust_bounded_paper thrust_bounded_us1976 paper; do
  [ -f "$ROOT/tests/regression/$c/expected.json" ] || { echo "SKIP: no tests/regression/$c"; exit 77; }
done
exec python3 "$ROOT/tests/cli/regression_reference.py" "$APOGEE" "$ROOT"
