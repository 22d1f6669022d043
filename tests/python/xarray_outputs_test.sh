#!/usr/bin/env bash
# xarray (Debian's python3-xarray and python3-h5netcdf) opens every output the stages write, a
# recording with mr windows, a coupled run's recording with gas diagnostics, average's maps and an
# mrsim output, a packed bed, a coupled checkpoint and a coupled recording with every output.frames.*
# field and the gas cells, with named dimensions and coordinates and no phony_dims (docs/formats.md,
# "Dimensions"); the checks are in check_xarray.py.
set -euo pipefail
source "$(dirname "$0")/../pipelines/lib.sh" "$@"
source "$(dirname "$0")/outputs_lib.sh"
make_recordings; make_maps; make_coupled; make_fields
$PY "$SRC/tests/python/check_xarray.py" "$WORK"/{recording,maps,mrsim,coupled,state,fields.checkpoint,fields}.h5
echo "PASS python_xarray_outputs"
