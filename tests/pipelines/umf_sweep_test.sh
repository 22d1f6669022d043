#!/usr/bin/env bash
# Validation (label `long`): pipelines/umf-sweep.sh on the small bed (scenes/bubbling_small.toml,
# packed here) from 0.1 to 0.5 m/s, 0.2 s per point averaged over its last 0.1 s
# (docs/physics.md 4.3, hazard 10). Checked against closed forms, not earlier output:
# - each fixed-bed window is steady: its centre-of-mass velocity changes by less than 2 % of the
#   weight's impulse (M dv/T < 0.02 W); a bubbling window's mean inertia is printed and enters the
#   plateau's balance;
# - the fixed bed follows Beetstra's closed form of the bed's own axial voidage profile (its 5 mm
#   fluid layers in series, voidage of each from the packed bed's spheres) within 2 %. The closed
#   form at the bed's mean voidage and top-surface height is printed beside it: it lies about 5 %
#   lower, because the drag grows faster than linearly with 1 - eps (Jensen's inequality over the
#   layers) and the rough top layer is mostly gas. The profile from the wall (the looser layer
#   there, through which gas can bypass) is printed too;
# - above 1.2 U_mf the plateau carries the buoyant weight less what the walls carry, plus the
#   windows' mean inertia (gas + walls - W = dP_z/dt averaged over each window), within 3 %;
# - U_mf is reported with its standard error, near the closed form's 0.31 m/s.
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
FBMR_BIN="$BIN" "$SRC/pipelines/umf-sweep.sh" --scene "$SRC/scenes/bubbling_small.toml" --out "$WORK/sweep" \
  --png "$WORK/sweep/umf_sweep.png" \
  --set fluid.steps_per_particle_step=2 --set fluid.coupling_interval_steps=10 | tee "$WORK/sweep.out"
$PY - "$WORK/sweep/umf_sweep.json" <<'PYEOF'
import json, sys
r = json.load(open(sys.argv[1]))
print("layer voidages: " + " ".join(f"{e:.3f}" for e in r["layer_voidages"]))
print(f"bed H {r['bed_height_m'] * 1e3:.2f} mm, eps {r['bed_voidage']:.4f} (core {r['core_voidage']:.4f}); "
      "voidage from the wall: " + ", ".join(f"{p['voidage']:.2f}" for p in r["voidage_profile"][:6]))
for p in r["points"]:
    print(f"U = {p['superficial_velocity_m_s']:.2f}: window {p['window_s']:.3f} s, mean inertia M dv/T = {p['inertia_over_weight']:+.4f} W")
    if p["fixed_bed"]:
        assert abs(p["inertia_over_weight"]) < 0.02, f"U = {p['superficial_velocity_m_s']}: not steady, M dv/T = {p['inertia_over_weight']:.3f} W"
        ratio = p["pressure_drop_pa"] / p["closed_form_own_layers_pa"]
        mean_ratio = p["pressure_drop_pa"] / p["closed_form_own_bed_pa"]
        print(f"U = {p['superficial_velocity_m_s']:.2f}: fixed-bed dP = {ratio:.3f} x the closed form of the bed's layers "
              f"({mean_ratio:.3f} x that at its mean eps and H)")
        assert 0.98 <= ratio <= 1.02, f"fixed bed at U = {p['superficial_velocity_m_s']}: {ratio:.3f} x closed form"
plateau, expected = r["plateau_pa"], r["plateau_expected_pa"]
print(f"plateau {plateau:.1f} Pa, expected (W - walls + inertia)/A = {expected:.1f} Pa, walls carry {100 * r['wall_share_of_weight']:.1f} % of W")
assert abs(plateau / expected - 1) <= 0.03, f"plateau {plateau:.1f} Pa vs {expected:.1f} Pa"
umf, sd = r["umf_m_s"], r["umf_sd_m_s"]
assert 0.27 <= umf <= 0.35 and sd < 0.03, f"U_mf = {umf} +- {sd} m/s"
print(f"ok: U_mf = {umf:.3f} +- {sd:.3f} m/s")
PYEOF
[[ -s $WORK/sweep/umf_sweep.png ]] || fail "no pressure-drop plot"
echo "PASS umf_sweep"
