#!/usr/bin/env bash
# ParaView's reader (Debian's python3-paraview, XDMFReader) opens the XDMF sidecar of a
# recording and reads back every frame's particles as recorded (check_paraview.py).
set -euo pipefail
source "$(dirname "$0")/../pipelines/lib.sh" "$@"
source "$(dirname "$0")/outputs_lib.sh"
make_recordings
PYTHONPATH="$SRC/python" $PY -m fluidbed_mr.xdmf "$WORK/recording.h5" >/dev/null
$PY "$SRC/tests/python/check_paraview.py" "$WORK/recording.h5" "$WORK/recording.xmf"
echo "PASS python_paraview"
