#!/usr/bin/env bash
# ParaView's reader (Debian's python3-paraview, XDMFReader) opens the XDMF sidecar of a
# recording and reads back every frame's particles as recorded, and of a coupled recording with
# every output.frames.* field also the gas cells and their fields (check_paraview.py).
set -euo pipefail
source "$(dirname "$0")/../pipelines/lib.sh" "$@"
source "$(dirname "$0")/outputs_lib.sh"
make_recordings; make_fields
for name in recording fields; do
  PYTHONPATH="$SRC/python" $PY -m fluidbed_mr.xdmf "$WORK/$name.h5" >/dev/null
  $PY "$SRC/tests/python/check_paraview.py" "$WORK/$name.h5" "$WORK/$name.xmf"
done
echo "PASS python_paraview"
