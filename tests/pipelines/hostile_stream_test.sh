#!/usr/bin/env bash
# Hostile streams and stops (docs/stream.md): each case ends with its exit code, one error line
# naming what is wrong, and no output that looks complete. An mrsim whose --out cannot be
# written is refused before it subscribes (the stream still goes whole to the next one); a live
# frame with a NaN or a header count whose byte size wraps around is refused by name; SIGTERM
# while a stopped subscriber holds the publisher back ends the run at once (linger 0); kill -9 of
# a recording run leaves a .partial that readers open only as explicitly partial.
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
PLUG="$SRC/scenes/kinematic_plug.toml"
MRPLUG="$SRC/tests/mrsim/scenes/kinematic_plug.toml"
ROGUE="$PY $SRC/tests/pipelines/rogue_stream.py"

# --- mrsim --out into a missing directory, with a live stream -----------------------------------
MR=(--scene "$MRPLUG" --set particles.count=150 --set mr.averages=1 --set map.nz=8 --set run.stop_after_mr=true)
EP=$(ipc_endpoint mr)
"$BIN/simulate" "${MR[@]}" --publish "$EP" --wait 1 --wait-timeout-s 60 >/dev/null 2>"$WORK/sim.err" &
PIDS+=($!); SIM=$!
wait_for_line "$WORK/sim.err" "waiting for 1 subscriber" --pid $SIM
refuse 3 "--out $WORK/missing/mr.h5: directory $WORK/missing does not exist" "$WORK/missing/mr.h5" \
  "$BIN/mrsim" "${MR[@]}" --from "$EP" --out "$WORK/missing/mr.h5"
[[ $(count_lines "$WORK/sim.err" "subscriber 1/1 connected") == 0 ]] || fail "the refused mrsim subscribed"
"$BIN/mrsim" "${MR[@]}" --from "$EP" --out "$WORK/mr.h5" >/dev/null 2>"$WORK/mr.err" \
  || fail "the stream was not whole for the next mrsim: $(cat "$WORK/mr.err")"
wait_ok $SIM "simulate failed"
[[ -e $WORK/mr.h5 ]] || fail "mrsim wrote no map"

# --- Live frames from a rogue publisher: a NaN position, a count that wraps around --------------
AVG=(--scene "$PLUG" --set particles.count=4 --timeout-s 30)
$ROGUE frame "$(ipc_endpoint nan)" 4 nan -- "$BIN/average" "${AVG[@]}" --from "$(ipc_endpoint nan)" \
  --out "$WORK/nan.h5" >"$WORK/rogue.out" 2>"$WORK/nan.err"
grep -q "^exit=4 " "$WORK/rogue.out" || fail "a NaN frame: $(cat "$WORK/rogue.out" "$WORK/nan.err")"
grep -q -F "frame #0: particle 1 has position z = nan (not finite)" "$WORK/nan.err" || fail "$(cat "$WORK/nan.err")"
[[ $(grep -c ": error: " "$WORK/nan.err") -eq 1 && ! -e $WORK/nan.h5 && ! -e $WORK/nan.h5.partial ]] \
  || fail "a NaN frame: $(cat "$WORK/nan.err")"
$ROGUE frame "$(ipc_endpoint wrap)" 2305843009213693953 short -- "$BIN/average" "${AVG[@]}" \
  --from "$(ipc_endpoint wrap)" --out "$WORK/wrap.h5" >"$WORK/rogue.out" 2>"$WORK/wrap.err"
grep -q "^exit=4 " "$WORK/rogue.out" || fail "a wrapping count: $(cat "$WORK/rogue.out" "$WORK/wrap.err")"
grep -q -F "position part has 24 bytes, expected 6917529027641081859 doubles" "$WORK/wrap.err" \
  || fail "$(cat "$WORK/wrap.err")"
[[ $(grep -c ": error: " "$WORK/wrap.err") -eq 1 && ! -e $WORK/wrap.h5 ]] || fail "$(cat "$WORK/wrap.err")"

# --- Stops while a stopped subscriber holds the publisher back ----------------------------------
# 150 particles for 100 s with a checkpoint (which flushes the recording) every 0.05 s: the queues
# fill long before the end, and the recording has flushed frames by then.
HELD=(--scene "$PLUG" --set particles.count=150 --set run.duration_s=100 --hwm 4 --stall-timeout-s 600
      --checkpoint-interval-s 0.05)
# start_held NAME: a run recording NAME.h5 that is held back by a stopped subscriber; sets SIM, SUB.
start_held() {
  local ep
  ep=$(ipc_endpoint "$1")
  "$BIN/simulate" "${HELD[@]}" --publish "$ep" --wait 1 --record "$WORK/$1.h5" --checkpoint "$WORK/$1.ck.h5" \
    >/dev/null 2>"$WORK/$1.err" &
  PIDS+=($!); SIM=$!
  wait_for_line "$WORK/$1.err" "waiting for 1 subscriber" --pid $SIM
  $ROGUE subscriber "$ep" plain "$WORK/$1.sub" &
  PIDS+=($!); SUB=$!
  wait_for_line "$WORK/$1.err" "subscriber 1/1 connected" --pid $SIM
  kill -STOP $SUB
  wait_for_line "$WORK/$1.err" "held back by a slow subscriber" --pid $SIM
  wait_for_line "$WORK/$1.err" "checkpoint 2 at" --pid $SIM
}

start_held term
kill -TERM $SIM
# The run ends at once (linger 0), not after the stall timeout or a linger of queued messages.
timeout 20 tail --pid=$SIM -f /dev/null || fail "simulate did not stop within 20 s of SIGTERM"
rc=0
wait $SIM || rc=$?
((rc == 130)) || fail "SIGTERM: exit $rc, expected 130: $(cat "$WORK/term.err")"
[[ $(grep -c ": error: " "$WORK/term.err") -eq 1 ]] || fail "SIGTERM: expected one error line: $(cat "$WORK/term.err")"
grep -q "stopped by signal" "$WORK/term.err" || fail "SIGTERM: $(cat "$WORK/term.err")"
[[ ! -e $WORK/term.h5 && ! -e $WORK/term.h5.partial ]] || fail "SIGTERM left a recording that looks complete"
kill -9 $SUB

start_held killed
kill -9 $SIM
wait $SIM || true
[[ ! -e $WORK/killed.h5 && -e $WORK/killed.h5.partial ]] || fail "kill -9 did not leave killed.h5.partial alone"
refuse 3 "killed.h5.partial: incomplete recording (its writer was killed)" "$WORK/avg.h5" \
  "$BIN/average" --scene "$PLUG" --set particles.count=150 --from "$WORK/killed.h5.partial" --out "$WORK/avg.h5"
PYTHONPATH="$SRC/python" $PY - "$WORK/killed.h5.partial" <<'PY' || fail "the killed run's recording is not readable"
import sys
from fluidbed_mr import open_recording
rec = open_recording(sys.argv[1], accept_partial=True)
frames = sum(1 for _ in rec)
assert "its writer was killed" in rec.partial_reason, rec.partial_reason
assert frames >= 10, frames  # flushed at checkpoint 2 (0.1 s: 10 frames of 10 ms)
print(f"killed run: {frames} frames readable, partial_reason '{rec.partial_reason}'")
PY
kill -9 $SUB
echo "PASS hostile_stream"
