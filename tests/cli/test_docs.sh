#!/usr/bin/env bash
# The documentation says what the tool prints (docs/dev/testing.md, "Documentation"): the tables
# of docs/reference/outputs.md equal `apogee fields`, and every shell example of README.md and
# docs/**/*.md is run (and its printed output compared) or marked illustrative
# (tests/cli/docs_check.py holds the rules).
# Usage: bash test_docs.sh /path/to/apogee /path/to/source_root
# Exit 0: pass; 1: fail; 77: skipped (no python3 or no binary).
set -u
APOGEE=${1:?usage: test_docs.sh APOGEE SOURCE_ROOT}
ROOT=${2:?usage: test_docs.sh APOGEE SOURCE_ROOT}
[ -x "$APOGEE" ] || { echo "SKIP: $APOGEE is not executable"; exit 77; }
PYTHON=$(command -v python3) || { echo "SKIP: python3 not found"; exit 77; }
exec "$PYTHON" "$ROOT/tests/cli/docs_check.py" "$APOGEE" "$ROOT"
