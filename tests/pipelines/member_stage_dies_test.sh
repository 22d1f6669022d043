#!/usr/bin/env bash
# pipelines/member.sh when one of its stages dies: the member ends at once with a non-zero exit
# and stops the other two, instead of leaving the subscribers to wait out a silence limit (the
# start-up discard sends them nothing for as long as it lasts, so they have none that is short).
# simulate is killed (SIGKILL) while it runs; then, in a second member, mrsim.
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
SCENE="$SRC/tests/mrsim/scenes/kinematic_pulsed.toml"
SETS=(--set particles.count=2000 --set map.nz=32 --set run.duration_s=400 --set run.settle_s=300)

for victim in simulate mrsim; do
  dir=$WORK/$victim
  mkdir -p "$dir"
  BUILD_DIR="$BUILD" PYTHON="$PY" "$SRC/pipelines/member.sh" "$SCENE" "$dir" "${SETS[@]}" 2>"$dir/member.log" &
  M=$!
  PIDS+=("$M")
  wait_for_line "$dir/member.log" "subscriber 2/2 connected" --pid "$M"
  pid=$(pgrep -P "$M" -f "bin/$victim ") || fail "no $victim under member.sh"
  kill -KILL "$pid"
  # member.sh must now end by itself; a member left waiting would hold this test until ctest's timeout.
  rc=0
  wait "$M" || rc=$?
  ((rc != 0)) || fail "member.sh exited 0 after its $victim was killed"
  for stage in simulate mrsim average; do
    ! pgrep -P "$M" -f "bin/$stage " >/dev/null || fail "$stage still runs after member.sh ended"
  done
  [[ ! -e $dir/mr.h5 && ! -e $dir/average.h5 ]] || fail "$victim killed: a complete-looking output was left"
  echo "ok: $victim killed -> member.sh exited $rc and stopped the others"
done
echo "PASS member_stage_dies"
