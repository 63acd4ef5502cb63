#!/usr/bin/env bash
# Every link of README.md and docs/**/*.md resolves (its #anchor to a heading), every repository
# path the pages cite exists, and every docs/ page the code cites exists (docs/dev/testing.md,
# "Documentation"; the rules in tests/cli/doc_links.py). The binary is not needed.
# Usage: bash test_doc_links.sh /path/to/apogee /path/to/source_root
# Exit 0: pass; 1: fail; 77: skipped (no python3).
set -u
ROOT=${2:?usage: test_doc_links.sh APOGEE SOURCE_ROOT}
PYTHON=$(command -v python3) || { echo "SKIP: python3 not found"; exit 77; }
exec "$PYTHON" "$ROOT/tests/cli/doc_links.py" "$ROOT"
