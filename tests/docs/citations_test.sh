#!/usr/bin/env bash
# The repository stands alone: no file cites a document outside it, every cited docs/ path
# exists, and every cited section, hazard and practice is a heading or item of its document
# (tests/docs/check_citations.py says what it checks).
set -euo pipefail
source "$(dirname "$0")/../pipelines/lib.sh" "$@"
$PY "$SRC/tests/docs/check_citations.py" "$SRC" || fail "citations outside docs/ or to missing sections (above)"
echo "PASS docs_citations"
