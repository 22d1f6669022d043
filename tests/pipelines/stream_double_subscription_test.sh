#!/usr/bin/env bash
# --wait counts connections, not subscription messages (docs/stream.md, "--wait and
# back-pressure"): one connection that subscribes to end twice is one subscriber, so --wait 2
# still waits; the stream starts only when a second subscriber connects, and both get it whole.
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
SCENE="$SRC/scenes/kinematic_plug.toml"
SMALL=(--set particles.count=1500 --set run.duration_s=1)
EP=$(ipc_endpoint)

"$BIN/simulate" --scene "$SCENE" "${SMALL[@]}" --publish "$EP" --wait 2 --wait-timeout-s 60 >/dev/null \
  2>"$WORK/sim.err" &
PIDS+=($!); SIM=$!
wait_for_line "$WORK/sim.err" "waiting for 2 subscriber" --pid $SIM
$PY "$SRC/tests/pipelines/rogue_stream.py" double-subscribe "$EP" "$WORK/rogue.out" &
PIDS+=($!); ROGUE=$!
wait_for_line "$WORK/sim.err" "ignored a repeated subscription to end" --pid $SIM
[[ $(count_lines "$WORK/sim.err" "subscriber 2/2 connected") == 0 ]] || fail "a repeated subscription was counted"
grep -q "subscriber 1/2 connected" "$WORK/sim.err" || fail "the double subscriber was not counted once"
# Still waiting: a real second subscriber now starts the stream, which both receive from frame 0.
"$BIN/average" --scene "$SCENE" "${SMALL[@]}" --from "$EP" --out "$WORK/avg.h5" --timeout-s 60
wait_ok "$SIM" "simulate failed"
wait_ok "$ROGUE" "the double subscriber failed"
cat "$WORK/sim.err"
grep -q "subscriber 2/2 connected" "$WORK/sim.err" || fail "the second subscriber was not counted"
grep -q "first=frame#0" "$WORK/rogue.out" || fail "the double subscriber missed the start: $(cat "$WORK/rogue.out")"
$CHECK plug "$WORK/avg.h5" 0.1 1000
echo "PASS stream_double_subscription"
