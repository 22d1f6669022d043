#!/usr/bin/env bash
# python3 -m fluidbed_mr.plot_diagnostics draws a coupled run's pressure drop, bed height and
# voidage range against time into a PNG of three panels; a kinematic recording (no gas
# diagnostics) is refused with one line and no file.
set -euo pipefail
source "$(dirname "$0")/../pipelines/lib.sh" "$@"
source "$(dirname "$0")/outputs_lib.sh"
make_recordings
make_coupled
export PYTHONPATH="$SRC/python"
$PY -m fluidbed_mr.plot_diagnostics "$WORK/coupled.h5" --png "$WORK/diagnostics.png" >/dev/null
$PY "$SRC/tests/python/check_png.py" "$WORK/diagnostics.png" 900 900 30000
expect_fail "a kinematic recording" $PY -m fluidbed_mr.plot_diagnostics "$WORK/rest.h5" --png "$WORK/rest.png"
expect_stderr "no gas diagnostics"
[[ $(wc -l <"$WORK/last.err") -eq 1 && ! -e "$WORK/rest.png" ]] || fail "one line and no plot: $(cat "$WORK/last.err")"
echo "PASS python_plot_diagnostics"
