#!/usr/bin/env bash
# A subscriber refuses a message part far larger than its scene's messages (ZMQ_MAXMSGSIZE, from
# particles.count: docs/stream.md, "Who can join") before allocating it: a 400 MB position part
# from a rogue publisher ends the subscriber with one error line, exit 4, no output, and a peak
# memory far below the part's size.
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
SCENE="$SRC/scenes/kinematic_plug.toml"
EP=$(ipc_endpoint)

$PY "$SRC/tests/pipelines/rogue_stream.py" big-part "$EP" 400000000 -- \
  "$BIN/average" --scene "$SCENE" --set particles.count=1500 --from "$EP" --out "$WORK/avg.h5" --timeout-s 30 \
  >"$WORK/rogue.out" 2>"$WORK/avg.err"
cat "$WORK/rogue.out" "$WORK/avg.err"
grep -q "^exit=4 " "$WORK/rogue.out" || fail "expected the subscriber to exit 4"
[[ $(grep -c ": error: " "$WORK/avg.err") -eq 1 ]] || fail "expected one error line"
grep -q "byte limit of this scene's messages" "$WORK/avg.err" || fail "the error line does not name the limit"
rss_kb=$(sed -E 's/.*maxrss_kb=([0-9]+).*/\1/' "$WORK/rogue.out")
((rss_kb < 200000)) || fail "the subscriber's peak memory was $rss_kb kB for a refused 400 MB part"
$CHECK absent "$WORK/avg.h5"
echo "PASS stream_part_limit (subscriber peak $rss_kb kB)"
