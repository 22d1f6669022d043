#!/usr/bin/env bash
# The coupled DEM-CFD through the command line: pack a tiny bed, run it with gas recording frames
# and fluid diagnostics, restart from a checkpoint bit for bit (gas state, AB3 histories and the
# coupling's frozen fields included, also mid-way through a coupling interval), average the
# recording, and fail loudly on bad gas setups.
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
SCENE="$SRC/tests/pipelines/scenes/coupled_tiny.toml"
BED=(--set particles.from_file="$WORK/bed.h5")

"$BIN/simulate" --scene "$SCENE" --pack "$WORK/bed.h5" >/dev/null

"$BIN/simulate" --scene "$SCENE" "${BED[@]}" --record "$WORK/rec.h5" --checkpoint "$WORK/full.h5" | tee "$WORK/run.out"
grep -q "mean bed pressure drop" "$WORK/run.out" || fail "no gas summary line"
# 3200 steps: the rows are re-sorted by position at steps 1000, 2000 and 3000 (coupling refreshes
# every step, so every due sort may go ahead).
grep -q " 3 row sorts" "$WORK/run.out" || fail "expected 3 row sorts in 3200 steps: $(grep -o '[0-9]* row sorts' "$WORK/run.out")"
# Restart half-way (step 1600), with the paper's interval and with a 7-step coupling interval
# (1600 = 7 x 228 + 4: the restart lands inside an interval, on the voidage ramp).
for k in 1 7; do
  K=(--set fluid.coupling_interval_steps=$k)
  "$BIN/simulate" --scene "$SCENE" "${BED[@]}" "${K[@]}" --checkpoint "$WORK/full$k.h5" >/dev/null
  "$BIN/simulate" --scene "$SCENE" "${BED[@]}" "${K[@]}" --set run.duration_s=0.002 --checkpoint "$WORK/half$k.h5" >/dev/null
  "$BIN/simulate" --scene "$SCENE" "${BED[@]}" "${K[@]}" --restart "$WORK/half$k.h5" --checkpoint "$WORK/resumed$k.h5" >/dev/null
done
$PY - "$WORK" <<'PYEOF'
import sys, h5py, numpy as np
w = sys.argv[1]


def coupled_state(path):
    """Every dataset and numeric attribute of /checkpoint/coupling (the gas's and the coupling's)."""
    out = {}
    group = h5py.File(path, "r")["checkpoint/coupling"]
    def add(name, obj):
        if isinstance(obj, h5py.Dataset) and obj.dtype.kind in "fiu":
            out[name] = obj[()]
        for key, value in obj.attrs.items():
            if np.asarray(value).dtype.kind in "fiu":
                out[f"{name}@{key}"] = np.asarray(value)
    add("", group)
    group.visititems(add)
    return out


def same_state(a, b):
    return a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)


for k in (1, 7):
    a, b = h5py.File(f"{w}/full{k}.h5", "r"), h5py.File(f"{w}/resumed{k}.h5", "r")
    for name in ("position", "velocity", "angular_velocity"):
        x, y = a["state"][name][()], b["state"][name][()]
        assert np.array_equal(x, y), f"K={k}: restart differs in {name}: max |diff| = {np.max(np.abs(x - y))}"
    fa, fb = coupled_state(f"{w}/full{k}.h5"), coupled_state(f"{w}/resumed{k}.h5")
    assert "gas/eps_rho" in fa and same_state(fa, fb), f"K={k}: gas state differs after the restart"
    assert a["checkpoint"].attrs["step"] == 3200
assert same_state(coupled_state(f"{w}/full.h5"), coupled_state(f"{w}/full1.h5")), "runs are not reproducible"
rec = h5py.File(f"{w}/rec.h5", "r")
d = rec["diagnostics"]
frames = rec["frames/position"].shape[0]
for name in ("pressure_drop", "bed_height", "voidage_min", "voidage_mean", "voidage_max", "inlet_mass_flow",
             "outlet_mass_flow", "gas_mass", "gas_mass_balance_error", "drag_voidage_clips",
             "momentum_exchange_residual", "drag_force_z"):
    assert name in d and d[name].shape == (frames,), f"diagnostics/{name} missing or wrong shape"
    assert d[name].attrs["units"] is not None
# Frame 0 (t = 0) precedes every step: its gas diagnostics are NaN (docs/formats.md); the
# others are measured.
assert rec["frames/time"][0] == 0.0 and np.isnan(d["gas_mass_balance_error"][0])
assert np.all(np.abs(d["gas_mass_balance_error"][1:]) < 1e-12), d["gas_mass_balance_error"][()]
assert np.all(d["voidage_min"][1:] > 0.25) and np.all(d["voidage_max"][1:] <= 1.0)
q = 0.6 * np.pi * 0.0044**2 * 1.168
assert np.all(np.abs(d["inlet_mass_flow"][1:] / q - 1) < 0.01), d["inlet_mass_flow"][()] / q
# The gas lifts the bed: by 4 ms the drag carries a good part of the bed's weight (0.0097 N).
assert d["drag_force_z"][-1] > 0.002, d["drag_force_z"][()]
print("ok: coupled restart bit-identical (K = 1 and 7); diagnostics", list(d))
PYEOF
"$BIN/average" --scene "$SCENE" --from "$WORK/rec.h5" --out "$WORK/avg.h5" >/dev/null

# Bad gas setups: a gas step beyond the acoustic limit (at start-up and during the run), restarting
# a coupled scene from a DEM-only checkpoint.
expect_fail "acoustic limit" "$BIN/simulate" --scene "$SCENE" "${BED[@]}" --set fluid.steps_per_particle_step=4
expect_stderr "docs/physics.md 6.3, hazard 16"
grep -c . "$WORK/last.err" | grep -qx 1 || fail "expected one error line, got: $(cat "$WORK/last.err")"
# A gas that outruns its step during the run: 40 m/s entering at voidage 1 passes the start-up
# check (Courant 0.22 with the inlet's velocity) but jets through the bed at ~150 m/s, and the
# runtime guard stops it with one line naming the time and the cell, exit 5.
rc=0
"$BIN/simulate" --scene "$SCENE" "${BED[@]}" --set run.duration_s=0.001 --set fluid.steps_per_particle_step=2 \
  --set fluid.superficial_velocity_m_s=40 --set fluid.inlet_voidage=1.0 >/dev/null 2>"$WORK/last.err" || rc=$?
[[ $rc == 5 ]] || fail "a gas beyond the acoustic limit during the run should exit 5, got $rc: $(cat "$WORK/last.err")"
grep -c "error" "$WORK/last.err" | grep -qx 1 || fail "expected one error line, got: $(cat "$WORK/last.err")"
expect_stderr "error: t = [0-9.e-]* s: gas cell (annulus 0, sector [0-3], layer [0-9]*) at |u| = .* acoustic Courant number"
"$BIN/simulate" --scene "$SCENE" "${BED[@]}" --set run.duration_s=0.0005 --set fluid.superficial_velocity_m_s=0 \
  --checkpoint "$WORK/gas0.h5" >/dev/null
DEMONLY="$SRC/scenes/dem_small.toml"
expect_fail "coupled restart from a DEM checkpoint" "$BIN/simulate" --scene "$DEMONLY" \
  --set particles.count=1210 --set bed.diameter_m=0.0088 --set bed.height_m=0.08 --restart "$WORK/gas0.h5"
expect_stderr "/checkpoint/coupling"
# A checkpoint of an older version (its gas and coupling in one vector /checkpoint/fluid_state):
# one line saying so, exit 3 (IoError).
cp "$WORK/gas0.h5" "$WORK/old.h5"
$PY - "$WORK/old.h5" <<'PYEOF'
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], "r+") as f:
    del f["checkpoint/coupling"]
    f["checkpoint"].create_dataset("fluid_state", data=np.zeros(10))
PYEOF
rc=0
"$BIN/simulate" --scene "$SCENE" "${BED[@]}" --restart "$WORK/old.h5" >/dev/null 2>"$WORK/last.err" || rc=$?
[[ $rc == 3 ]] || fail "an old-version checkpoint should exit 3, got $rc: $(cat "$WORK/last.err")"
grep -c . "$WORK/last.err" | grep -qx 1 || fail "expected one error line, got: $(cat "$WORK/last.err")"
expect_stderr "old.h5: a checkpoint of an older version .*rerun it"
echo "PASS coupled_pipeline"
