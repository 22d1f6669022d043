#!/usr/bin/env bash
# tcp streams are CURVE-authenticated and encrypted (docs/stream.md, "Who can join"): without
# --keys neither end starts; a peer without the study's keys (no CURVE, or a key pair of its own)
# is refused by the publisher and receives nothing; a subscriber with the keys of another study
# stops with one error line; a subscriber with the study's keys receives the whole stream.
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
SCENE="$SRC/scenes/kinematic_plug.toml"
SMALL=(--set particles.count=1500 --set run.duration_s=0.5)
EP=$(tcp_endpoint)
ROGUE="$PY $SRC/tests/pipelines/rogue_stream.py"

"$BIN/simulate" --make-keys "$WORK/keys" >/dev/null
"$BIN/simulate" --make-keys "$WORK/other" >/dev/null
[[ $(stat -c %a "$WORK/keys/publisher.secret") == 600 ]] || fail "the publisher's secret key is not private"
expect_fail "--make-keys over existing keys" "$BIN/simulate" --make-keys "$WORK/keys"
expect_stderr "exists; keys are never replaced"

expect_fail "tcp publisher without keys" "$BIN/simulate" --scene "$SCENE" "${SMALL[@]}" --publish "$EP"
expect_stderr "a tcp stream is authenticated and encrypted (CURVE): give --keys DIR"
expect_fail "tcp subscriber without keys" "$BIN/average" --scene "$SCENE" "${SMALL[@]}" --from "$EP" \
  --out "$WORK/x.h5"
expect_stderr "a tcp stream is authenticated and encrypted (CURVE): give --keys DIR"

"$BIN/simulate" --scene "$SCENE" "${SMALL[@]}" --publish "$EP" --keys "$WORK/keys" --wait 1 >/dev/null \
  2>"$WORK/sim.err" &
PIDS+=($!); SIM=$!
wait_for_line "$WORK/sim.err" "waiting for 1 subscriber" --pid $SIM
$ROGUE subscriber "$EP" plain "$WORK/plain.out" &
PIDS+=($!); PLAIN=$!
KEYS="$WORK/keys" $ROGUE subscriber "$EP" foreign "$WORK/foreign.out" &
PIDS+=($!); FOREIGN=$!
wait_for_line "$WORK/sim.err" "refused a connection on $EP" --pid $SIM --count 2
grep -q "its key is not the study's subscriber key" "$WORK/sim.err" || fail "the foreign key was not refused by ZAP"
rc=0
"$BIN/average" --scene "$SCENE" "${SMALL[@]}" --from "$EP" --keys "$WORK/other" --out "$WORK/other.h5" \
  --timeout-s 30 2>"$WORK/other.err" || rc=$?
cat "$WORK/other.err"
((rc == 4)) || fail "a subscriber with another study's keys exited $rc, expected 4"
grep -q "refused this subscriber's handshake" "$WORK/other.err" || fail "the refusal is not named"
$CHECK absent "$WORK/other.h5"
[[ $(count_lines "$WORK/sim.err" "subscriber 1/1 connected") == 0 ]] || fail "a peer without the keys was counted"

"$BIN/average" --scene "$SCENE" "${SMALL[@]}" --from "$EP" --keys "$WORK/keys" --out "$WORK/avg.h5" --timeout-s 60
wait_ok "$SIM" "simulate failed"
kill -TERM $PLAIN $FOREIGN
wait_ok "$PLAIN" "the plain subscriber failed"
wait_ok "$FOREIGN" "the foreign-key subscriber failed"
for f in plain foreign; do
  grep -q "^messages=0 " "$WORK/$f.out" || fail "the $f subscriber received messages: $(cat "$WORK/$f.out")"
done
$CHECK plug "$WORK/avg.h5" 0.1 1000
echo "PASS stream_curve"
