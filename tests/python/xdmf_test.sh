#!/usr/bin/env bash
# python3 -m fluidbed_mr.xdmf writes a recording's ParaView sidecar RECORDING.xmf that references
# exactly what the recording holds (check_xdmf.py); an incomplete recording is refused with one
# line unless --accept-partial.
set -euo pipefail
source "$(dirname "$0")/../pipelines/lib.sh" "$@"
source "$(dirname "$0")/outputs_lib.sh"
make_recordings
export PYTHONPATH="$SRC/python"
[[ $($PY -m fluidbed_mr.xdmf "$WORK/recording.h5") == "$WORK/recording.xmf" ]] || fail "xdmf: the sidecar's path"
$PY "$SRC/tests/python/check_xdmf.py" "$WORK/recording.h5" "$WORK/recording.xmf"
mkdir "$WORK/elsewhere"
$PY -m fluidbed_mr.xdmf "$WORK/rest.h5" --out "$WORK/elsewhere/rest.xmf" >/dev/null
$PY "$SRC/tests/python/check_xdmf.py" "$WORK/rest.h5" "$WORK/elsewhere/rest.xmf"
cp "$WORK/rest.h5" "$WORK/cut.h5"
$PY -c 'import sys, h5py, numpy; h5py.File(sys.argv[1], "r+").attrs["complete"] = numpy.int64(0)' "$WORK/cut.h5"
expect_fail "an incomplete recording" $PY -m fluidbed_mr.xdmf "$WORK/cut.h5"
expect_stderr "incomplete recording"
[[ $(wc -l <"$WORK/last.err") -eq 1 && ! -e "$WORK/cut.xmf" ]] || fail "one line and no sidecar: $(cat "$WORK/last.err")"
$PY -m fluidbed_mr.xdmf "$WORK/cut.h5" --accept-partial >/dev/null
$PY "$SRC/tests/python/check_xdmf.py" "$WORK/cut.h5" "$WORK/cut.xmf"
echo "PASS python_xdmf"
