#!/usr/bin/env bash
# Plug flow through simulate -> average over ipc, recorded at the same time:
# every particle-based and frame-1 map equals V, frame 2 lies in [0, V], and replaying the
# recording gives exactly the maps the live stream gave.
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
SCENE="$SRC/scenes/kinematic_plug.toml"
EP=$(ipc_endpoint)

"$BIN/average" --scene "$SCENE" --from "$EP" --out "$WORK/live.h5" --timeout-s 60 &
PIDS+=($!); AVG=$!
"$BIN/simulate" --scene "$SCENE" --publish "$EP" --wait 1 --record "$WORK/rec.h5"
wait_ok "$AVG" "average on the live stream failed"

"$BIN/average" --scene "$SCENE" --from "$WORK/rec.h5" --out "$WORK/replay.h5"
$CHECK plug "$WORK/live.h5" 0.1 1000
$CHECK equal "$WORK/live.h5" "$WORK/replay.h5"
echo "PASS stream_plug"
