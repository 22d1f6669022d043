#!/usr/bin/env bash
# The output.frames.* keys: a coupled recording with every per-frame field and the gas cells holds
# what the run computed (check_frame_fields.py), its XDMF sidecar names the particles' and the gas
# grid's datasets with their shapes (check_xdmf.py); with the keys off a recording holds none of
# them; a DEM scene without [fluid] refuses the gas keys in one line, a kinematic run reports them
# unused in one line each.
set -euo pipefail
source "$(dirname "$0")/../pipelines/lib.sh" "$@"
source "$(dirname "$0")/outputs_lib.sh"
make_fields
export PYTHONPATH="$SRC/python"
$PY "$SRC/tests/python/check_frame_fields.py" "$WORK/fields.h5" "$WORK/fields.checkpoint.h5"
$PY -m fluidbed_mr.xdmf "$WORK/fields.h5" >/dev/null
$PY "$SRC/tests/python/check_xdmf.py" "$WORK/fields.h5" "$WORK/fields.xmf"

"$BIN/simulate" --scene "${COUPLED[@]}" --set particles.from_file="$WORK/state.h5" --set run.duration_s=1e-5 \
  --set output.frames.interval_s=5e-6 --record "$WORK/plain.h5" >/dev/null 2>&1 || fail "simulate (keys off)"
$PY - "$WORK/plain.h5" <<'PYEOF' || fail "a recording with the keys off holds extra fields"
import sys, h5py
with h5py.File(sys.argv[1], "r") as f:
    extra = [n for n in ("gas_grid", "frames/angular_velocity", "frames/contact_force", "frames/gas_force",
                         "frames/gas_voidage", "frames/cell") if n in f]
if extra:
    sys.exit(f"keys off, yet {extra}")
from fluidbed_mr import FormatError, open_recording
with open_recording(sys.argv[1]) as rec:
    frame = rec.frame(0)
    assert rec.particle_fields == [] and rec.gas_grid is None and frame.angular_velocity is None, "reader: extras"
    try:
        rec.gas(0)
        sys.exit("reader: gas(0) of a recording without the gas")
    except FormatError as e:
        assert "output.frames.gas" in str(e), e
PYEOF

expect_fail "gas fields without [fluid]" "$BIN/simulate" --scene "$SRC/scenes/dem_small.toml" \
  --set particles.from_file="$WORK/state.h5" --set output.frames.gas=true --record "$WORK/dem.h5"
expect_stderr "output.frames.gas = true: the scene has no \[fluid\] table"
[[ $(wc -l <"$WORK/last.err") -eq 1 ]] || fail "one error line: $(cat "$WORK/last.err")"

"$BIN/simulate" --scene "${REST[@]}" --set output.frames.contact_force=true --set output.frames.gas=true \
  --record "$WORK/kinematic.h5" >/dev/null 2>"$WORK/kinematic.err" || fail "simulate (kinematic)"
for key in output.frames.contact_force output.frames.gas; do
  [[ $(grep -c "warning: .*$key is set but not used by this run" "$WORK/kinematic.err") -eq 1 ]] ||
    fail "kinematic: no warning for $key: $(cat "$WORK/kinematic.err")"
done
echo "PASS python_frame_fields"
