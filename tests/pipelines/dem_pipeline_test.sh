#!/usr/bin/env bash
# The DEM through the command line: pack a small bed, run it recording frames and diagnostics,
# restart from a checkpoint bit for bit, average the recording, and fail loudly on bad setups.
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
SCENE="$SRC/scenes/dem_small.toml"
BED=(--set particles.from_file="$WORK/bed.h5")

"$BIN/simulate" --scene "$SCENE" --pack "$WORK/bed.h5" | tee "$WORK/pack.out"
grep -q "packing fraction" "$WORK/pack.out" || fail "no packing report"

"$BIN/simulate" --scene "$SCENE" "${BED[@]}" --record "$WORK/rec.h5" --checkpoint "$WORK/full.h5"
"$BIN/simulate" --scene "$SCENE" "${BED[@]}" --set run.duration_s=0.01 --checkpoint "$WORK/half.h5" >/dev/null
"$BIN/simulate" --scene "$SCENE" "${BED[@]}" --restart "$WORK/half.h5" --checkpoint "$WORK/resumed.h5" >/dev/null
$PY - "$WORK/full.h5" "$WORK/resumed.h5" "$WORK/rec.h5" <<'PYEOF'
import sys, h5py, numpy as np
a, b, rec = (h5py.File(p, "r") for p in sys.argv[1:4])
for name in ("position", "velocity", "angular_velocity"):
    x, y = a["state"][name][()], b["state"][name][()]
    assert np.array_equal(x, y), f"restart differs in {name}: max |diff| = {np.max(np.abs(x - y))}"
assert a["checkpoint"].attrs["step"] == b["checkpoint"].attrs["step"] == 16000, dict(a["checkpoint"].attrs)
d = rec["diagnostics"]
for name in ("time", "kinetic_energy", "max_overlap_fraction", "contacts_per_particle", "steps_per_second"):
    assert name in d and d[name].shape == (11,), f"diagnostics/{name} missing or wrong shape"
assert rec["frames/position"].shape == (11, 400, 3)
print("ok: restart bit-identical at step", a["checkpoint"].attrs["step"], "; diagnostics", list(d))
PYEOF
"$BIN/average" --scene "$SCENE" --from "$WORK/rec.h5" --out "$WORK/avg.h5" >/dev/null

# Bad setups: no initial state, a restart with another step, a step far too large.
expect_fail "no from_file" "$BIN/simulate" --scene "$SCENE"
expect_stderr "--pack"
expect_fail "restart with another dt" "$BIN/simulate" --scene "$SCENE" "${BED[@]}" --restart "$WORK/half.h5" \
  --set integration.time_step_s=1e-6
expect_stderr "time step"
rc=0
"$BIN/simulate" --scene "$SCENE" "${BED[@]}" --set integration.time_step_s=4e-5 2>"$WORK/last.err" >/dev/null || rc=$?
[[ $rc == 5 ]] || fail "an unstable run should exit 5 (InstabilityError), got $rc"
expect_stderr "time_step_s"
# Just beyond AB3's limit for the tangential contact mode (3.34 us for a 5 m/s impact of these
# particles, docs/physics.md 6.3): refused before the first step, one line, exit 5.
rc=0
"$BIN/simulate" --scene "$SCENE" "${BED[@]}" --set integration.time_step_s=3.5e-6 2>"$WORK/last.err" >/dev/null || rc=$?
[[ $rc == 5 ]] || fail "a step beyond the AB3 limit should exit 5 (InstabilityError), got $rc"
[[ $(wc -l <"$WORK/last.err") == 1 ]] || fail "expected one error line: $(cat "$WORK/last.err")"
expect_stderr "integration.time_step_s = 3.5e-06 s is beyond AB3's stability limit 3.34e-06 s for the tangential contact mode"
echo "PASS dem_pipeline"
