#!/usr/bin/env bash
# A deliberately slow subscriber (stopped mid-stream until the publisher reports that it has been
# held back for a second) applies back-pressure: the publisher waits, nothing is dropped, and
# both subscribers end with the same complete maps.
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
SCENE="$SRC/scenes/kinematic_plug.toml"
SMALL=(--set particles.count=1500)  # long stream, small messages
EP=$(ipc_endpoint)

"$BIN/average" --scene "$SCENE" "${SMALL[@]}" --from "$EP" --out "$WORK/fast.h5" --timeout-s 60 &
PIDS+=($!); FAST=$!
"$BIN/average" --scene "$SCENE" "${SMALL[@]}" --from "$EP" --out "$WORK/slow.h5" --timeout-s 60 &
PIDS+=($!); SLOW=$!
"$BIN/simulate" --scene "$SCENE" "${SMALL[@]}" --set run.duration_s=60 --publish "$EP" --wait 2 --hwm 4 >"$WORK/sim.out" 2>"$WORK/sim.err" &
PIDS+=($!); SIM=$!
wait_for_line "$WORK/sim.err" "subscriber 2/2 connected" --pid $SIM
held=$(count_lines "$WORK/sim.err" "held back by a slow subscriber")
kill -STOP $SLOW
wait_for_line "$WORK/sim.err" "held back by a slow subscriber" --pid $SIM --count $((held + 1))
kill -CONT $SLOW
wait_ok "$SIM" "simulate failed"
wait_ok "$FAST" "fast subscriber failed"
wait_ok "$SLOW" "slow subscriber failed"
cat "$WORK/sim.out"
grep -Eq 'waiting for slow subscribers' "$WORK/sim.out" || fail "simulate did not report back-pressure"
waited=$(sed -E 's/.*, ([0-9.]+) s waiting for slow subscribers.*/\1/' "$WORK/sim.out")
$PY -c "import sys; sys.exit(0 if float(sys.argv[1]) >= 1.0 else 1)" "$waited" ||
  fail "publisher waited only $waited s, though it reported a hold-back of 1 s"
$CHECK equal "$WORK/fast.h5" "$WORK/slow.h5"
$CHECK plug "$WORK/slow.h5" 0.1 1000
echo "PASS slow_subscriber"
