#!/usr/bin/env bash
# pipelines/slice-thickness.sh on two members of a tiny kinematic plug (every particle at
# v_z = V): every thickness and both slice shapes give v_z = V wherever a map is defined, so the
# largest profile difference from the reference thickness and the member-to-member floor (the
# members hold the same frames) are zero to round-off; each map's summed slice weight equals the
# sum over the recorded frames of eq 3 / eq 5 for that thickness, computed here from the positions
# (the thickness reaches the averager, with the Gaussian's tenth-width definition); the CSV has a
# row per shape and thickness and the PNG is written. A continuation is checked against the
# earlier recording: the same run's first frames pass, another run's frames are refused.
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
export BUILD_DIR="$BUILD" PY
SCENE=(--scene "$SRC/scenes/kinematic_plug.toml" --set particles.count=3000 --set run.duration_s=0.05
       --set study.members=2)
for k in 0 1; do
  "$BIN/simulate" "${SCENE[@]}" --set study.member=$k --record "$WORK/m$k.h5" >/dev/null 2>&1
done
"$BIN/simulate" "${SCENE[@]}" --set study.member=0 --set run.duration_s=0.02 --record "$WORK/m0_early.h5" \
  >/dev/null 2>&1
"$BIN/simulate" "${SCENE[@]}" --set study.member=0 --set motion.velocity_m_s=0.2 --record "$WORK/other.h5" \
  >/dev/null 2>&1

"$SRC/pipelines/slice-thickness.sh" --out "$WORK/st" --thicknesses-mm "2 5 10" --reference-mm 5 \
  "$WORK/m0.h5=$WORK/m0_early.h5" "$WORK/m1.h5" >"$WORK/st.log" 2>&1 || { cat "$WORK/st.log"; fail "slice-thickness.sh failed"; }
grep -q "the 3 frames of $WORK/m0_early.h5 are bit-identical" "$WORK/st.log" || fail "no overlap line: $(cat "$WORK/st.log")"
[[ -s $WORK/st/slice_thickness.png ]] || fail "no slice_thickness.png"

PYTHONPATH="$SRC/python" $PY - "$WORK" <<'PYEOF'
import csv, math, sys
import numpy as np
from fluidbed_mr import load_map, open_recording
work = sys.argv[1]
rows = list(csv.DictReader(open(f"{work}/st/slice_thickness.csv")))
assert sorted((r["method"], float(r["thickness_mm"])) for r in rows) == sorted(
    (m, t) for m in ("particle_tophat", "particle_gaussian") for t in (2.0, 5.0, 10.0)), rows
for r in rows:
    assert int(r["pixels"]) > 50, r
    assert float(r["max_profile_diff_from_reference_m_s"]) <= 1e-14, r
    assert float(r["noise_floor_member0_vs_member1_m_s"]) <= 1e-14, r
    t = float(r["thickness_mm"])
    assert math.isclose(float(r["gaussian_sigma_mm"]), t / (2 * math.sqrt(2 * math.log(10))), rel_tol=1e-12), r
with open_recording(f"{work}/m0.h5") as rec:
    y = np.array([f.position[:, 1] for f in rec])           # (frames, N): the plug moves along z only
for t_mm in (2, 5, 10):
    merged = load_map(f"{work}/st/slice_{t_mm}mm.h5", "particle_tophat")
    v = merged.velocity_z[merged.defined]
    assert v.size > 50 and np.max(np.abs(v - 0.1)) <= 1e-15, (t_mm, np.max(np.abs(v - 0.1)))
    half = t_mm / 2e3
    sigma = half / math.sqrt(2 * math.log(10))
    expected = {"particle_tophat": float(np.sum(np.abs(y) < half)),
                "particle_gaussian": float(np.sum(np.exp(-y**2 / (2 * sigma**2))))}
    for method, want in expected.items():
        got = float(np.nansum(load_map(f"{work}/st/member0/slice_{t_mm}mm.h5", method).weight))
        assert math.isclose(got, want, rel_tol=1e-9), (method, t_mm, got, want)
print("slice_thickness.csv ok:", len(rows), "rows")
PYEOF

expect_fail "another run's frames as the earlier recording" "$SRC/pipelines/slice-thickness.sh" --out "$WORK/bad" \
  --thicknesses-mm 5 "$WORK/m0.h5=$WORK/other.h5"
expect_stderr "frame 0 differs from $WORK/other.h5"
expect_fail "reference not among the thicknesses" "$SRC/pipelines/slice-thickness.sh" --out "$WORK/bad" \
  --thicknesses-mm 2 --reference-mm 5 "$WORK/m0.h5"
expect_stderr "reference-mm 5 is not one of"
echo "PASS slice_thickness"
