#!/usr/bin/env bash
# average --merge sums the members' weighted sums and weights (averaging_methods.h, MethodSums):
# a kinematic run (pulsed field) of 61 frames split in time into 2 and into 3 members (each its
# own run of the same scene over its own span of frames), merged, gives the single run's five maps
# to 1e-12 m/s, where the mean of the members' maps differs visibly (the field is time-dependent
# and the members hold unequal frame counts). Then the refusals: another grid, other methods,
# other slice parameters, another member count, a member twice, a member missing.
set -euo pipefail
source "$2/tests/pipelines/lib.sh" "$@"
source "$SRC/tests/pipelines/merge_lib.sh"
SCENE="$SRC/scenes/kinematic_pulsed.toml"
SET=(--set particles.count=2000)

# run NAME SETTLE_S DURATION_S [average options...]: a recording of frames settle..duration, averaged.
run() {
  local name=$1 settle=$2 duration=$3
  shift 3
  "$BIN/simulate" --scene "$SCENE" "${SET[@]}" --set run.settle_s="$settle" --set run.duration_s="$duration" \
    --record "$WORK/$name.rec.h5" >/dev/null 2>&1
  "$BIN/average" --scene "$SCENE" "${SET[@]}" --from "$WORK/$name.rec.h5" --out "$WORK/$name.h5" "$@" >/dev/null
}
member() { echo --set study.members="$1" --set study.member="$2"; }

run single 0 0.6
# shellcheck disable=SC2046
{
  run m2_0 0 0.25 $(member 2 0)
  run m2_1 0.26 0.6 $(member 2 1)
  run m3_0 0 0.15 $(member 3 0)
  run m3_1 0.16 0.35 $(member 3 1)
  run m3_2 0.36 0.6 $(member 3 2)
}
$MERGE study "$WORK/m3_1.h5" 3 1 0

"$BIN/average" --merge "$WORK/m2_1.h5" "$WORK/m2_0.h5" --out "$WORK/merged2.h5" >/dev/null
"$BIN/average" --merge "$WORK/m3_0.h5" "$WORK/m3_2.h5" "$WORK/m3_1.h5" --out "$WORK/merged3.h5" >/dev/null
for m in 2 3; do
  echo "merge of $m members against the single run:"
  $MERGE maps_close "$WORK/single.h5" "$WORK/merged$m.h5" 1e-12
  $MERGE study "$WORK/merged$m.h5" "$m" "$(seq -s, 0 $((m - 1)))" 1
done
$MERGE mean_differs "$WORK/single.h5" "$WORK/m2_0.h5" "$WORK/m2_1.h5" 1e-4

# Refusals, one line naming the file.
# shellcheck disable=SC2046
{
  run grid 0.26 0.6 $(member 2 1) --set map.nx=32
  run methods 0.26 0.6 $(member 2 1) --methods frame1,frame2
  run sigma 0.26 0.6 $(member 2 1) --set slice.gaussian_sigma_m=1.5e-3
}
cp "$WORK/m2_0.h5" "$WORK/m2_0_again.h5"
refuse_merge average "grid" "$WORK/grid.h5: map grid 32 x 64" "$WORK/m2_0.h5" "$WORK/grid.h5"
refuse_merge average "methods" "$WORK/methods.h5: methods frame1,frame2, $WORK/m2_0.h5 has frame1,frame2,particle_tophat" \
  "$WORK/m2_0.h5" "$WORK/methods.h5"
refuse_merge average "slice parameter" "$WORK/sigma.h5: slice.gaussian_sigma_m = 0.0015" "$WORK/m2_0.h5" "$WORK/sigma.h5"
refuse_merge average "member count" "$WORK/m3_1.h5: is from a study of 3 members" "$WORK/m2_0.h5" "$WORK/m3_1.h5"
refuse_merge average "duplicated member" "$WORK/m2_0_again.h5: holds member 0, which $WORK/m2_0.h5 holds too" \
  "$WORK/m2_0.h5" "$WORK/m2_0_again.h5"
refuse_merge average "missing member" "member 1 of 3 missing: the merge holds 41 frames of members 0, 2" \
  "$WORK/m3_0.h5" "$WORK/m3_2.h5"
expect_fail "a recording is not an average output" "$BIN/average" --merge "$WORK/m2_0.h5" "$WORK/single.rec.h5" --out "$WORK/bad.h5"
expect_stderr "single.rec.h5"

"$BIN/average" --merge "$WORK/m3_0.h5" "$WORK/m3_2.h5" --accept-partial --out "$WORK/partial.h5" >/dev/null 2>"$WORK/partial.err"
grep -q "warning: partial study: member 1 of 3 missing" "$WORK/partial.err" || fail "no partial warning: $(cat "$WORK/partial.err")"
$MERGE study "$WORK/partial.h5" 3 0,2 0
frames=$($PY -c "import h5py; print(h5py.File('$WORK/partial.h5', 'r')['maps'].attrs['frames'])")
[[ $frames == 41 ]] || fail "the partial merge should hold 16 + 25 = 41 frames, has $frames"
echo "PASS average_merge"
