#!/usr/bin/env bash
# A subscriber that holds the publisher back longer than --stall-timeout-s is dropped with a
# named warning (docs/stream.md, "--wait and back-pressure"); the other subscriber's stream goes
# on and ends complete; the stalled one, once resumed, stops with an error and writes nothing.
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
SCENE="$SRC/scenes/kinematic_plug.toml"
SMALL=(--set particles.count=1500 --set run.duration_s=3)  # 300 frames: far more than the queues hold
EP=$(ipc_endpoint)

"$BIN/average" --scene "$SCENE" "${SMALL[@]}" --from "$EP" --out "$WORK/live.h5" --timeout-s 60 &
PIDS+=($!); LIVE=$!
"$BIN/average" --scene "$SCENE" "${SMALL[@]}" --from "$EP" --out "$WORK/stalled.h5" --timeout-s 60 \
  2>"$WORK/stalled.err" &
PIDS+=($!); STALLED=$!
"$BIN/simulate" --scene "$SCENE" "${SMALL[@]}" --publish "$EP" --wait 2 --hwm 4 --stall-timeout-s 2 \
  >/dev/null 2>"$WORK/sim.err" &
PIDS+=($!); SIM=$!
wait_for_line "$WORK/sim.err" "subscriber 2/2 connected" --pid $SIM
kill -STOP $STALLED
wait_for_line "$WORK/sim.err" "warning: STALLED SUBSCRIBER: a subscriber on $EP held the publisher back for 2 s" \
  --pid $SIM
wait_ok "$LIVE" "the live subscriber failed"
wait_ok "$SIM" "simulate failed after dropping a stalled subscriber"
kill -CONT $STALLED
rc=0
wait $STALLED || rc=$?
cat "$WORK/stalled.err"
((rc == 4)) || fail "the stalled subscriber exited $rc, expected 4 (the stream it missed)"
[[ $(grep -c ": error: " "$WORK/stalled.err") -eq 1 ]] || fail "expected one error line from the stalled subscriber"
$CHECK absent "$WORK/stalled.h5"
[[ ! -e $WORK/stalled.h5.partial ]] || fail "the stalled subscriber left a .partial"
$CHECK plug "$WORK/live.h5" 0.1 1000
echo "PASS stream_stall"
