#!/usr/bin/env bash
# docs/examples/subscriber.py, the stream protocol of docs/stream.md in plain Python:
#   1. it receives a short live stream from simulate --publish (frames and mr windows) and reports
#      the counts the scene implies: F = floor((duration - settle) / interval) + 1 frames,
#      averages x nz windows of round(window / sample interval) + 1 samples each;
#   2. it stops with exit code 4 and names the gap when a sequence number is skipped (a publisher
#      written here with pyzmq sends frames #0 and #2).
# No sleeps: simulate --wait 1 holds the stream until the subscriber has subscribed to `end`.
set -euo pipefail
source "$(dirname "$0")/../pipelines/lib.sh" "$@"
SUBSCRIBER="$SRC/docs/examples/subscriber.py"
EP=$(ipc_endpoint)

$PY "$SUBSCRIBER" "$EP" --topics frame,mr --timeout-s 60 >"$WORK/sub.out" 2>"$WORK/sub.err" &
PIDS+=($!); SUB=$!
"$BIN/simulate" --scene "$SRC/scenes/quick_mr.toml" --set particles.count=300 --set run.duration_s=0.05 \
  --set mr.averages=1 --set map.nz=4 --publish "$EP" --wait 1 --wait-timeout-s 60 2>"$WORK/sim.err" >/dev/null ||
  fail "simulate failed: $(cat "$WORK/sim.err")"
wait_ok "$SUB" "subscriber.py on the live stream: $(cat "$WORK/sub.err")"
grep -q "subscriber 1/1 connected" "$WORK/sim.err" || fail "simulate never counted the subscription to end"
# 0.05 s / 0.01 s + 1 = 6 frames; 1 average x 4 lines = 4 windows of 3.38 ms / 10 us + 1 = 339 samples.
grep -q "complete: 6 frames, 1356 mr samples in 4 windows, 300 particles" "$WORK/sub.out" ||
  fail "unexpected summary: $(cat "$WORK/sub.out")"

EP2=$(ipc_endpoint gap)
$PY - "$EP2" <<'PYEOF' &
import struct, sys
import zmq
sock = zmq.Context().socket(zmq.XPUB)
sock.bind(sys.argv[1])
while sock.recv() != b"\x01end":  # the subscriber's subscriptions, `end` last
    pass
n = 2
position, velocity, radius = bytes(8 * 3 * n), bytes(8 * 3 * n), bytes(8 * n)
for sequence in (0, 2):
    header = struct.pack("<IHHQdQIIIIdd", 0x524D4246, 2, 1, sequence, 0.01 * sequence, n, 7, 0, 0, 0, 0.0, 0.0)
    sock.send_multipart([b"frame", header, position, velocity, radius])
sock.setsockopt(zmq.LINGER, 5000)
sock.close()
PYEOF
PIDS+=($!)
rc=0
$PY "$SUBSCRIBER" "$EP2" --timeout-s 30 >"$WORK/gap.out" 2>"$WORK/gap.err" || rc=$?
((rc == 4)) || fail "a skipped sequence number: expected exit 4, got $rc ($(cat "$WORK/gap.err"))"
grep -q "frame message #2: gap, expected #1" "$WORK/gap.err" || fail "gap not named: $(cat "$WORK/gap.err")"
echo "PASS subscriber_example"
