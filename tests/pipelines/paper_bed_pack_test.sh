#!/usr/bin/env bash
# Validation (label `long`, minutes): pack the paper's 30,250 particles with the paper's contact
# law. Expected (paper Table 1; docs/physics.md 9): a settled bed of about 30 mm, voidage about 0.40.
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
"$BIN/simulate" --scene "$SRC/scenes/paper.toml" --pack "$WORK/bed.h5" 2>/dev/null | tee "$WORK/pack.out"
$PY - "$WORK/pack.out" "$WORK/bed.h5" <<'PYEOF'
import re, sys, h5py, numpy as np
text = open(sys.argv[1]).read()
height = float(re.search(r"bed height ([0-9.]+) mm", text).group(1))
phi = float(re.search(r"packing fraction ([0-9.]+)", text).group(1))
assert 28.0 <= height <= 32.0, f"bed height {height} mm, expected 30 +- 2 mm"
assert 0.57 <= phi <= 0.63, f"packing fraction {phi}, expected 0.60 +- 0.03"
with h5py.File(sys.argv[2], "r") as f:
    p, r = f["state/position"][()], f["particles/radius"][()]
    assert p.shape == (30250, 3)
    rc = np.hypot(p[:, 0], p[:, 1])
    assert np.all(rc + r <= 0.022 * (1 + 1e-3)), "a particle left the tube"
    assert np.all(p[:, 2] - r >= -1e-6), "a particle is below the plate"
print(f"ok: bed height {height} mm, packing fraction {phi}")
PYEOF
echo "PASS paper_bed_pack"
