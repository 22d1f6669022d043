#!/usr/bin/env bash
# Validation (label `long`, ~8 minutes on 2 cores): pipelines/umf-sweep.sh on the small bed
# (scenes/bubbling_small.toml, packed here: 30 mm, eps ~0.40) from 0.1 to 0.5 m/s.
# Expected (docs/physics.md 4.3, hazard 10): below U_mf the fixed-bed pressure drop follows Beetstra's
# closed form at eps = 0.40 (the narrow tube's looser wall layer lowers it a few percent);
# the bed starts to fluidise near U_mf = 0.31 m/s; above it Delta P levels off below the buoyant
# bed weight per area, 158.7 Pa (wall friction carries part of the bed in a 17.6 mm tube).
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
FBMR_BIN="$BIN" "$SRC/pipelines/umf-sweep.sh" --scene "$SRC/scenes/bubbling_small.toml" --out "$WORK/sweep" \
  --set fluid.steps_per_particle_step=2 --set fluid.coupling_interval_steps=10 | tee "$WORK/sweep.out"
$PY - "$WORK/sweep.out" "$WORK/sweep/umf_sweep.csv" <<'PYEOF'
import re, sys, numpy as np
text = open(sys.argv[1]).read()
umf = float(re.search(r"U_mf = ([0-9.]+) m/s", text).group(1))
data = np.loadtxt(sys.argv[2], delimiter=",", skiprows=1)
closed = {0.1: 41.4, 0.2: 92.3, 0.25: 121.6}  # docs/physics.md 4.3, eps = 0.40, H = 30 mm
for u, dp in data[:, :2]:
    if round(u, 3) in closed:
        ratio = dp / closed[round(u, 3)]
        print(f"U = {u:.2f}: fixed-bed dP {dp:.1f} Pa = {ratio:.3f} x closed form")
        assert 0.92 <= ratio <= 1.03, f"fixed-bed pressure drop at U = {u}: {dp} Pa vs {closed[round(u, 3)]} Pa"
assert 0.27 <= umf <= 0.35, f"U_mf = {umf} m/s, expected near 0.31"
plateau = data[data[:, 0] >= 0.4, 1].mean()
assert 0.85 * 158.7 <= plateau <= 1.03 * 158.7, f"plateau {plateau} Pa"
print(f"ok: U_mf = {umf} m/s, plateau {plateau:.1f} Pa")
PYEOF
echo "PASS umf_sweep"
