#!/usr/bin/env bash
# A kinematic acquisition (pulsed field, random_permutation) split into 2 and into 3 study members
# (common/study.h): each member acquires its block of the one schedule, and mrsim --merge of the
# members gives the single run's k-space (1e-12 relative) and map (1e-12 m/s). The 2 members
# read one live stream beside the single run; the 3 members replay its recording. Then the
# refusals: another sequence, grid, seed or member count, a member twice, a member missing.
set -euo pipefail
source "$2/tests/pipelines/lib.sh" "$@"
source "$SRC/tests/pipelines/merge_lib.sh"
MR="$PY $SRC/tests/mrsim/check_mr.py"
SCENE="$SRC/tests/mrsim/scenes/kinematic_pulsed.toml"
SET=(--set particles.count=150 --set mr.averages=2 --set run.duration_s=1.3)
member() { echo --set study.members="$1" --set study.member="$2"; }

EP=$(ipc_endpoint merge)
"$BIN/mrsim" --scene "$SCENE" "${SET[@]}" --from "$EP" --out "$WORK/single.h5" --timeout-s 60 2>"$WORK/single.err" &
SINGLE=$!; PIDS+=("$SINGLE")
M2=()
for k in 0 1; do
  # shellcheck disable=SC2046
  "$BIN/mrsim" --scene "$SCENE" "${SET[@]}" $(member 2 $k) --from "$EP" --out "$WORK/m2_$k.h5" --timeout-s 60 \
    2>"$WORK/m2_$k.err" &
  M2+=($!); PIDS+=($!)
done
"$BIN/simulate" --scene "$SCENE" "${SET[@]}" --publish "$EP" --wait 3 --record "$WORK/rec.h5" --record-mr >/dev/null 2>&1
wait_ok "$SINGLE" "mrsim single run: $(cat "$WORK/single.err")"
for k in 0 1; do wait_ok "${M2[$k]}" "mrsim member $k of 2: $(cat "$WORK/m2_$k.err")"; done
for k in 0 1 2; do
  # shellcheck disable=SC2046
  "$BIN/mrsim" --scene "$SCENE" "${SET[@]}" $(member 3 $k) --from "$WORK/rec.h5" --out "$WORK/m3_$k.h5" 2>/dev/null
done

# Each member records which member it is; 2 members of 2 averages acquire one whole average each.
$MERGE study "$WORK/m2_1.h5" 2 1 0
$MERGE study "$WORK/m3_2.h5" 3 2 0
for k in 0 1; do
  [[ $($MERGE unvisited "$WORK/m2_$k.h5") == 0 && $($MR attr "$WORK/m2_$k.h5" excitations) == 64 ]] ||
    fail "member $k of 2 should hold one whole average: 64 excitations, no line unvisited"
done

"$BIN/mrsim" --merge "$WORK/m2_1.h5" "$WORK/m2_0.h5" --out "$WORK/merged2.h5" 2>/dev/null
"$BIN/mrsim" --merge "$WORK/m3_2.h5" "$WORK/m3_0.h5" "$WORK/m3_1.h5" --out "$WORK/merged3.h5" 2>/dev/null
for m in 2 3; do
  echo "merge of $m members against the single run:"
  $MERGE kspace_close "$WORK/single.h5" "$WORK/merged$m.h5" 1e-12
  $MERGE maps_close "$WORK/single.h5" "$WORK/merged$m.h5" 1e-12
  held=$(seq -s, 0 $((m - 1)))
  $MERGE study "$WORK/merged$m.h5" "$m" "$held" 1
done
[[ $($MR attr "$WORK/merged3.h5" excitations) == 128 ]] || fail "the merge of 3 should hold 128 excitations"

# Refusals, one line naming the file.
"$BIN/mrsim" --scene "$SCENE" "${SET[@]}" $(member 2 1) --set mr.seed=2 --from "$WORK/rec.h5" --out "$WORK/seed.h5" 2>/dev/null
"$BIN/mrsim" --scene "$SCENE" "${SET[@]}" $(member 2 1) --set mr.flow_gradient_t_m=0.04 --from "$WORK/rec.h5" \
  --out "$WORK/flow.h5" 2>/dev/null
"$BIN/mrsim" --scene "$SCENE" "${SET[@]}" $(member 2 1) --set map.nz=32 --from "$WORK/rec.h5" --out "$WORK/grid.h5" 2>/dev/null
cp "$WORK/m2_0.h5" "$WORK/m2_0_again.h5"
refuse_merge mrsim "schedule seed" "$WORK/seed.h5: /mr seed = 2, $WORK/m2_0.h5 has 1" "$WORK/m2_0.h5" "$WORK/seed.h5"
refuse_merge mrsim "sequence" "$WORK/flow.h5: /mr flow_gradient_t_m = 0.04" "$WORK/m2_0.h5" "$WORK/flow.h5"
refuse_merge mrsim "grid" "$WORK/grid.h5: its map grid is" "$WORK/m2_0.h5" "$WORK/grid.h5"
refuse_merge mrsim "member count" "$WORK/m3_1.h5: /mr study_members = 3" "$WORK/m2_0.h5" "$WORK/m3_1.h5"
refuse_merge mrsim "duplicated member" "$WORK/m2_0_again.h5: holds member 0, which $WORK/m2_0.h5 holds too" \
  "$WORK/m2_0.h5" "$WORK/m2_0_again.h5" "$WORK/m2_1.h5"
unvisited=$($PY -c "
import h5py, numpy as np
v = sum(h5py.File(f, 'r')['mr']['line_visits'][()] for f in ('$WORK/m3_0.h5', '$WORK/m3_2.h5'))
print(int((v == 0).sum()))")
refuse_merge mrsim "missing member" "member 1 of 3 missing: the merge holds 85 of the 128 excitations scheduled; $unvisited of 64 k-space lines never visited" \
  "$WORK/m3_0.h5" "$WORK/m3_2.h5"

# Accepted as partial: the file says what it holds.
"$BIN/mrsim" --merge "$WORK/m3_0.h5" "$WORK/m3_2.h5" --accept-partial --out "$WORK/partial.h5" 2>"$WORK/partial.err"
grep -q "warning: partial acquisition: member 1 of 3 missing" "$WORK/partial.err" || fail "no partial warning: $(cat "$WORK/partial.err")"
$MERGE study "$WORK/partial.h5" 3 0,2 0
[[ $($MR attr "$WORK/partial.h5" excitations) == 85 && $($MR attr "$WORK/partial.h5" scheduled_excitations) == 128 &&
   $($MR attr "$WORK/partial.h5" unvisited_lines) == "$unvisited" ]] ||
  fail "the partial merge should say 85 of 128 excitations and $unvisited unvisited lines"
echo "partial merge of members 0, 2 of 3: 85 of 128 excitations, $unvisited of 64 lines never visited"
echo "PASS mrsim_merge"
