# Makes the outputs the stages write, from small scenes, for the tests of the Python side
# (xarray, the fluidbed_mr reader, XDMF, plots). Source after lib.sh; the files go to $WORK.
#   make_recordings: recording.h5  kinematic plug (every velocity (0, 0, 0.1 m/s)), frames and mr windows
#                    rest.h5       kinematic rest (every velocity 0)
#   make_maps:       maps.h5       average of recording.h5: the five averaging methods
#                    mrsim.h5      mrsim of recording.h5: mr_type and /mr
#   make_coupled:    coupled.h5    a coupled DEM-CFD recording: /diagnostics with the gas columns
#                    state.h5      the bed it starts from (simulate --pack)
#   make_fields:     fields.h5     a coupled recording of every step (8) with every output.frames.*
#                                  field and the gas cells, state.h5 in a tube twice as wide (2
#                                  annuli: wedges and hexahedra); fields.checkpoint.h5 its last instant
PLUG=("$SRC/tests/mrsim/scenes/kinematic_plug.toml" --set particles.count=200 --set run.duration_s=0.08
      --set mr.averages=1 --set map.nz=8 --set map.nx=16)
REST=("$SRC/scenes/kinematic_rest.toml" --set particles.count=100 --set run.duration_s=0.05)
COUPLED=("$SRC/tests/pipelines/scenes/coupled_tiny.toml")
FIELDS=(--set output.frames.angular_velocity=true --set output.frames.contact_force=true
        --set output.frames.gas_force=true --set output.frames.gas=true)

make_recordings() {
  "$BIN/simulate" --scene "${PLUG[@]}" --record "$WORK/recording.h5" --record-mr >/dev/null 2>&1 || fail "simulate (plug)"
  "$BIN/simulate" --scene "${REST[@]}" --record "$WORK/rest.h5" >/dev/null 2>&1 || fail "simulate (rest)"
}

make_maps() {
  "$BIN/average" --scene "${PLUG[@]}" --from "$WORK/recording.h5" --out "$WORK/maps.h5" >/dev/null 2>&1 || fail "average"
  "$BIN/mrsim" --scene "${PLUG[@]}" --from "$WORK/recording.h5" --out "$WORK/mrsim.h5" >/dev/null 2>&1 || fail "mrsim"
}

make_coupled() {
  "$BIN/simulate" --scene "${COUPLED[@]}" --pack "$WORK/state.h5" >/dev/null 2>&1 || fail "simulate --pack"
  "$BIN/simulate" --scene "${COUPLED[@]}" --set particles.from_file="$WORK/state.h5" --set run.duration_s=0.002 \
    --record "$WORK/coupled.h5" >/dev/null 2>&1 || fail "simulate (coupled)"
}

make_fields() {
  [[ -e $WORK/state.h5 ]] || "$BIN/simulate" --scene "${COUPLED[@]}" --pack "$WORK/state.h5" >/dev/null 2>&1 ||
    fail "simulate --pack"
  "$BIN/simulate" --scene "${COUPLED[@]}" --set particles.from_file="$WORK/state.h5" --set run.duration_s=1e-5 \
    --set bed.diameter_m=0.0176 --set fluid.annuli=2 --set output.frames.interval_s=1.25e-6 "${FIELDS[@]}" \
    --record "$WORK/fields.h5" \
    --checkpoint "$WORK/fields.checkpoint.h5" >/dev/null 2>&1 || fail "simulate (coupled, every frame field)"
}
