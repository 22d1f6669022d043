#!/usr/bin/env bash
# Killing the publisher mid-stream makes the subscriber fail within its timeout with one clear
# line, and leaves no complete-looking output.
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
SCENE="$SRC/scenes/kinematic_plug.toml"
EP=$(ipc_endpoint)

"$BIN/average" --scene "$SCENE" --from "$EP" --out "$WORK/out.h5" --timeout-s 8 2>"$WORK/avg.err" &
PIDS+=($!); AVG=$!
"$BIN/simulate" --scene "$SCENE" --set run.duration_s=1000 --publish "$EP" --wait 1 --hwm 4 >/dev/null \
  2>"$WORK/sim.err" &
PIDS+=($!); SIM=$!
wait_for_line "$WORK/sim.err" "subscriber 1/1 connected" --pid $SIM
kill -9 $SIM
start=$(date +%s)
rc=0
wait $AVG || rc=$?
elapsed=$(( $(date +%s) - start ))
cat "$WORK/avg.err"
[[ $rc != 0 ]] || fail "average exited 0 after its publisher was killed"
(( elapsed <= 9 )) || fail "average took $elapsed s to notice, timeout was 8 s"
grep -q "publisher" "$WORK/avg.err" || fail "error does not mention the publisher"
[[ $(grep -c "error" "$WORK/avg.err") == 1 ]] || fail "expected exactly one error line"
$CHECK absent "$WORK/out.h5"
echo "PASS publisher_dies"
