#!/usr/bin/env bash
# --wait counts connections that subscribed, each once (docs/stream.md, "--wait and
# back-pressure"): a peer with the study's keys (CURVE) that holds open a second connection which
# never subscribes, and subscribes to end twice on its first, is one subscriber, so --wait 2 still
# waits; the stream starts only when a second subscriber subscribes, and both get it whole.
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
SCENE="$SRC/scenes/kinematic_plug.toml"
SMALL=(--set particles.count=1500 --set run.duration_s=1)
EP=$(tcp_endpoint)
"$BIN/simulate" --make-keys "$WORK/keys" >/dev/null

"$BIN/simulate" --scene "$SCENE" "${SMALL[@]}" --publish "$EP" --keys "$WORK/keys" --wait 2 --wait-timeout-s 60 \
  >/dev/null 2>"$WORK/sim.err" &
PIDS+=($!); SIM=$!
wait_for_line "$WORK/sim.err" "waiting for 2 subscriber" --pid $SIM
# The rogue's silent connection has finished its handshake before its other one subscribes.
KEYS="$WORK/keys" $PY "$SRC/tests/pipelines/rogue_stream.py" double-subscribe-silent "$EP" "$WORK/rogue.out" &
PIDS+=($!); ROGUE=$!
wait_for_line "$WORK/sim.err" "ignored a repeated subscription to end on $EP from connection-" --pid $SIM
[[ $(count_lines "$WORK/sim.err" "subscriber 2/2 connected") == 0 ]] || fail "the silent connection was counted"
[[ $(count_lines "$WORK/sim.err" "subscriber 1/2 connected") == 1 ]] || fail "the double subscriber was not counted once"
"$BIN/average" --scene "$SCENE" "${SMALL[@]}" --from "$EP" --keys "$WORK/keys" --out "$WORK/avg.h5" --timeout-s 60
wait_ok "$SIM" "simulate failed"
wait_ok "$ROGUE" "the double subscriber failed"
cat "$WORK/sim.err"
grep -q "subscriber 2/2 connected" "$WORK/sim.err" || fail "the second subscriber was not counted"
grep -q "first=frame#0" "$WORK/rogue.out" || fail "the double subscriber missed the start: $(cat "$WORK/rogue.out")"
$CHECK plug "$WORK/avg.h5" 0.1 1000
echo "PASS stream_double_subscription_curve"
