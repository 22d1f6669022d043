#!/usr/bin/env bash
# Validation (label `long`, ~15 minutes on 2 cores): the small bubbling bed (scenes/bubbling_small.toml:
# the paper's particles, contact law, gas and 30 mm bed in a 17.6 mm tube) at 2 U_mf.
# Expected (docs/physics.md 9, hazard 11; the paper's Fig 4):
#   * time-averaged bed pressure drop = buoyant bed weight per area, 158.7 Pa, within 3 %;
#   * the gas mass balance holds to round-off; inlet mass flow = rho_g U A;
#   * the bed expands (docs/physics.md 9: ~40-47 mm) and bubbles (the pressure drop fluctuates);
#   * gulf stream: the time-averaged particle flux is up near the axis and down near the wall.
# Run with the faster coupling (gas every 2 steps, refresh every 10) that the issue 5 note
# measures against the paper's steps.
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
SCENE="$SRC/scenes/bubbling_small.toml"
"$BIN/simulate" --scene "$SCENE" --pack "$WORK/bed.h5" >/dev/null 2>&1
"$BIN/simulate" --scene "$SCENE" --set particles.from_file="$WORK/bed.h5" \
  --set fluid.steps_per_particle_step=2 --set fluid.coupling_interval_steps=10 \
  --set run.duration_s=1.2 --set run.settle_s=0.2 --record "$WORK/run.h5" 2>/dev/null | tee "$WORK/run.out"
"$BIN/average" --scene "$SCENE" --from "$WORK/run.h5" --out "$WORK/avg.h5" >/dev/null
# Keep the run for inspection (figures, maps, the issue note's numbers).
mkdir -p "$BUILD/Testing" && cp "$WORK/run.h5" "$BUILD/Testing/bubbling_small_run.h5" && cp "$WORK/avg.h5" "$BUILD/Testing/bubbling_small_maps.h5"
$PY - "$WORK/run.h5" "$WORK/avg.h5" <<'PYEOF'
import sys, h5py, numpy as np
rec, avg = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
d = rec["diagnostics"]
t = d["time"][()]
keep = t >= 0.2 - 1e-9
dp = d["pressure_drop"][()][keep]
n, dp_, rho_p, rho_g, g, R = 4840, 1.2e-3, 900.0, 1.168, 9.81, 0.0088
w_over_a = n * np.pi / 6 * dp_**3 * (rho_p - rho_g) * g / (np.pi * R * R)
mean = dp.mean()
print(f"bed pressure drop over 0.2-1.2 s: mean {mean:.2f} Pa (W/A = {w_over_a:.2f} Pa, {100 * (mean / w_over_a - 1):+.2f} %), "
      f"std {dp.std():.1f} Pa, range {dp.min():.1f}-{dp.max():.1f} Pa")
assert abs(mean / w_over_a - 1) < 0.03, "time-averaged pressure drop off the bed weight by more than 3 %"
assert dp.std() > 2.0, "no pressure fluctuations: the bed is not bubbling"
assert np.all(np.abs(d["gas_mass_balance_error"][()]) < 1e-12)
q = 0.6 * np.pi * R * R
inflow = d["inlet_mass_flow"][()][keep]
assert np.all(np.abs(inflow / (q * 1.168) - 1) < 0.01), inflow / (q * 1.168)
# Expansion from the frames: the height below which 95 % of the particles lie.
pos = rec["frames/position"][()]
vel = rec["frames/velocity"][()]
ft = rec["frames/time"][()] if "time" in rec["frames"] else np.linspace(0.2, 0.7, pos.shape[0])
z95 = np.percentile(pos[:, :, 2], 95, axis=1).mean()
print(f"95 % of the particles below {z95 * 1e3:.1f} mm on average (settled bed 30 mm)")
assert z95 > 0.032, "the bed did not expand"
# Gulf stream: the time-averaged vertical particle flux per unit area (sum of v_z over the
# particles in a radial bin, per bin area) in the bed body (10-25 mm), relative to the mean flux
# over the whole cross-section, is up near the axis and down near the wall. (The mean itself is
# zero only over many bubble periods.)
r = np.hypot(pos[:, :, 0], pos[:, :, 1])
slab = (pos[:, :, 2] > 0.010) & (pos[:, :, 2] < 0.025)
vz = vel[:, :, 2]
volume = np.pi / 6 * dp_**3
def flux(lo, hi):
    # solids volume flux per unit area (m/s): sum of V_p v_z / (bin area x slab height x frames)
    sel = slab & (r >= lo) & (r < hi)
    return vz[sel].sum() * volume / (np.pi * (hi * hi - lo * lo) * 0.015 * pos.shape[0])
mean = flux(0.0, R)
inner = flux(0.0, 0.003) - mean
outer = flux(0.0068, R) - mean
print(f"time-averaged solids flux in the bed body (10-25 mm) relative to the cross-section mean "
      f"({mean * 1e3:+.2f} mm/s): r < 3 mm {inner * 1e3:+.2f} mm/s, r > 6.8 mm {outer * 1e3:+.2f} mm/s")
assert inner > 0.0 and outer < 0.0, "no gulf-stream circulation (up at the axis, down at the wall)"
m = avg["maps/particle_tophat/velocity_z"][()]
assert np.isfinite(m).sum() > 100, "average produced no particle map"
print("ok")
PYEOF
echo "PASS bubbling_small"
