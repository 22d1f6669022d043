#!/usr/bin/env bash
# The particles' axial momentum balance of a coupled run from the recording's /diagnostics: over
# each frame interval (P_z(frame) - P_z(previous)) / interval = gas + cylinder + plate + lid - W
# (Newton's second law summed over the particles: the pair forces cancel, docs/physics.md 3, 5.6). The
# tiny bed is switched on at 2 U_mf from rest: the gas lifts it off the plate as a slug, so the
# balance is tested while every term changes.
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
SCENE="$SRC/tests/pipelines/scenes/coupled_tiny.toml"
BED=(--set particles.from_file="$WORK/bed.h5")

"$BIN/simulate" --scene "$SCENE" --pack "$WORK/bed.h5" >/dev/null
"$BIN/simulate" --scene "$SCENE" "${BED[@]}" --set run.duration_s=0.006 --record "$WORK/rec.h5" | tee "$WORK/run.out"
grep -q "axial force on the particles" "$WORK/run.out" || fail "no axial force summary line"
$PY - "$WORK/rec.h5" <<'PYEOF'
import sys, h5py, numpy as np
d = h5py.File(sys.argv[1], "r")["diagnostics"]
for name, unit in (("momentum_z", "kg m/s"), ("weight", "N"), ("gas_force_z", "N"), ("cylinder_force_z", "N"),
                   ("plate_force_z", "N"), ("lid_force_z", "N")):
    assert name in d and d[name].attrs["units"] in (unit, unit.encode()), f"diagnostics/{name} missing or not {unit}"
t, P, W = d["time"][()], d["momentum_z"][()], d["weight"][()]
assert np.all(W == W[0]) and W[0] > 0, W
W = W[0]
forces = d["gas_force_z"][1:] + d["cylinder_force_z"][1:] + d["plate_force_z"][1:] + d["lid_force_z"][1:] - W
dPdt = np.diff(P) / np.diff(t)
residual = dPdt - forces
print(f"weight {W:.5g} N; per frame interval: gas {d['gas_force_z'][1]:.3g} -> {d['gas_force_z'][-1]:.3g} N, "
      f"plate {d['plate_force_z'][1]:.3g} -> {d['plate_force_z'][-1]:.3g} N, cylinder up to "
      f"{np.max(np.abs(d['cylinder_force_z'][1:])):.3g} N, |dP/dt| up to {np.max(np.abs(dPdt)) / W:.3f} W")
print(f"balance residual / W: mean {np.mean(residual) / W:.2e}, mean |.| {np.mean(np.abs(residual)) / W:.2e}, "
      f"max |.| {np.max(np.abs(residual)) / W:.2e} over {residual.size} intervals")
# Every term moves: the gas lifts the bed off the plate (more than its weight at first), the plate
# lets go, the wall's friction holds the rising bed back, and the bed accelerates.
gas, plate = d["gas_force_z"][1:], d["plate_force_z"][1:]
assert np.all(gas > 0.5 * W) and plate[0] > 0.5 * W and plate[-1] < 0.1 * W, (gas / W, plate / W)
assert np.max(np.abs(dPdt)) > 0.5 * W, dPdt / W
# The balance closes to 1 % of W on average over the run and in every interval to 2 %.
assert abs(np.mean(residual)) < 0.01 * W and np.mean(np.abs(residual)) < 0.01 * W, residual / W
assert np.max(np.abs(residual)) < 0.02 * W, residual / W
print("ok: axial balance F_gas + F_walls - W = dP_z/dt closes")
# The frame at t = 0 precedes every step: what a step computes is NaN there, not a solver's zeros
# (docs/formats.md, /diagnostics); what the state gives is measured.
assert t[0] == 0.0 and d["steps_per_second"][0] == 0.0, (t[0], d["steps_per_second"][0])
for name in ("pressure_drop", "contacts_per_particle", "max_overlap_fraction", "voidage_mean", "gas_mass",
             "inlet_mass_flow", "max_gas_speed"):
    assert np.isnan(d[name][0]) and np.all(np.isfinite(d[name][1:])), (name, d[name][:3])
for name in ("kinetic_energy", "momentum_z", "bed_height"):
    assert np.all(np.isfinite(d[name][()])), name
print("ok: the frame before the first step holds NaN where a step measures")
PYEOF
echo "PASS coupled_force_balance"
