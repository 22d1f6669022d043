#!/usr/bin/env bash
# The Python reader python/fluidbed_mr, imported from the source tree as the README says
# (PYTHONPATH=python), returns what the stages wrote: check_reader.py.
set -euo pipefail
source "$(dirname "$0")/../pipelines/lib.sh" "$@"
source "$(dirname "$0")/outputs_lib.sh"
make_recordings; make_maps; make_coupled
PYTHONPATH="$SRC/python" $PY "$SRC/tests/python/check_reader.py" "$WORK"
echo "PASS python_reader"
