#!/usr/bin/env bash
# An ipc endpoint is never taken from anyone (docs/stream.md, "Who can join"): a publisher refuses
# a path that holds a file (left untouched) or another publisher's live socket (whose stream goes
# on, to its own subscriber, complete), and replaces only a stale socket, one nobody listens on.
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
SCENE="$SRC/scenes/kinematic_plug.toml"
SMALL=(--set particles.count=1500)

# refuse_bind TEXT ENDPOINT: simulate exits 3 with one error line containing TEXT.
refuse_bind() {
  local rc=0
  "$BIN/simulate" --scene "$SCENE" "${SMALL[@]}" --publish "$2" --wait 1 --wait-timeout-s 5 >/dev/null \
    2>"$WORK/last.err" || rc=$?
  ((rc == 3)) || fail "--publish $2: expected exit 3, got $rc: $(cat "$WORK/last.err")"
  [[ $(grep -c ": error: " "$WORK/last.err") -eq 1 ]] || fail "expected one error line: $(cat "$WORK/last.err")"
  grep -q -F -- "$1" "$WORK/last.err" || fail "error line lacks '$1': $(cat "$WORK/last.err")"
  echo "refused: $(cat "$WORK/last.err")"
}

# A plain file at the path.
echo "not a socket" >"$WORK/data.ipc"
sum=$(md5sum <"$WORK/data.ipc")
refuse_bind "$WORK/data.ipc exists and is not a socket" "ipc://$WORK/data.ipc"
[[ $(md5sum <"$WORK/data.ipc") == "$sum" ]] || fail "the file at the ipc path was changed"

# A second publisher on a live publisher's path; the first one's stream is unharmed.
EP=$(ipc_endpoint)
"$BIN/simulate" --scene "$SCENE" "${SMALL[@]}" --publish "$EP" --wait 1 >/dev/null 2>"$WORK/sim.err" &
PIDS+=($!); SIM=$!
wait_for_line "$WORK/sim.err" "waiting for 1 subscriber" --pid $SIM
refuse_bind "another publisher is live on $WORK/stream.ipc" "$EP"
"$BIN/average" --scene "$SCENE" "${SMALL[@]}" --from "$EP" --out "$WORK/avg.h5" --timeout-s 60
wait_ok "$SIM" "the first publisher failed"
[[ ! -e $WORK/stream.ipc ]] || fail "the publisher left its socket behind"
$CHECK plug "$WORK/avg.h5" 0.1 1000

# A stale socket (its publisher killed by SIGKILL) is replaced.
"$BIN/simulate" --scene "$SCENE" "${SMALL[@]}" --publish "$EP" --wait 1 >/dev/null 2>"$WORK/dead.err" &
PIDS+=($!); DEAD=$!
wait_for_line "$WORK/dead.err" "waiting for 1 subscriber" --pid $DEAD
kill -9 $DEAD
wait $DEAD || true
[[ -S $WORK/stream.ipc ]] || fail "expected the killed publisher's stale socket"
"$BIN/average" --scene "$SCENE" "${SMALL[@]}" --from "$EP" --out "$WORK/avg2.h5" --timeout-s 60 &
PIDS+=($!); AVG=$!
"$BIN/simulate" --scene "$SCENE" "${SMALL[@]}" --publish "$EP" --wait 1 >/dev/null
wait_ok "$AVG" "the subscriber of the replacing publisher failed"
$CHECK equal "$WORK/avg.h5" "$WORK/avg2.h5"
echo "PASS stream_ipc_guard"
