#!/usr/bin/env bash
# A subscriber killed mid-stream (while it was holding the publisher back) does not stall or
# kill the publisher, and the other subscriber's maps equal those replayed from the recording.
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
SCENE="$SRC/scenes/kinematic_plug.toml"
SMALL=(--set particles.count=1500)  # long stream, small messages
EP=$(ipc_endpoint)

"$BIN/average" --scene "$SCENE" "${SMALL[@]}" --from "$EP" --out "$WORK/survivor.h5" --timeout-s 60 &
PIDS+=($!); SURVIVOR=$!
"$BIN/average" --scene "$SCENE" "${SMALL[@]}" --from "$EP" --out "$WORK/victim.h5" --timeout-s 60 &
PIDS+=($!); VICTIM=$!
"$BIN/simulate" --scene "$SCENE" "${SMALL[@]}" --set run.duration_s=60 --publish "$EP" --wait 2 --hwm 4 \
  --record "$WORK/rec.h5" 2>"$WORK/sim.err" &
PIDS+=($!); SIM=$!
# Stop the victim only once the publisher has counted it, then kill it while it holds the
# publisher back (a hold-back the publisher reports after the victim was stopped).
wait_for_line "$WORK/sim.err" "subscriber 2/2 connected" --pid $SIM
held=$(count_lines "$WORK/sim.err" "held back by a slow subscriber")
kill -STOP $VICTIM
wait_for_line "$WORK/sim.err" "held back by a slow subscriber" --pid $SIM --count $((held + 1))
kill -9 $VICTIM
wait_ok "$SIM" "simulate failed after a subscriber died"
wait_ok "$SURVIVOR" "the surviving subscriber failed"
$CHECK absent "$WORK/victim.h5"
"$BIN/average" --scene "$SCENE" "${SMALL[@]}" --from "$WORK/rec.h5" --out "$WORK/replay.h5"
$CHECK equal "$WORK/survivor.h5" "$WORK/replay.h5"
echo "PASS subscriber_dies"
