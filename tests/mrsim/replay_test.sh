#!/usr/bin/env bash
# Streaming and HDF5 replay give identical maps and k-space; --reconstruct reproduces the map
# from the stored k-space exactly; bad input gets one clear error line and a non-zero exit.
set -euo pipefail
source "$2/tests/pipelines/lib.sh" "$@"
MR="$PY $SRC/tests/mrsim/check_mr.py"
SCENE="$SRC/tests/mrsim/scenes/kinematic_gulf_stream.toml"
SET=(--set particles.count=300)
EP=$(ipc_endpoint replay)
"$BIN/mrsim" --scene "$SCENE" "${SET[@]}" --from "$EP" --out "$WORK/live.h5" --timeout-s 60 2>"$WORK/live.err" &
LIVE=$!; PIDS+=("$LIVE")
"$BIN/simulate" --scene "$SCENE" "${SET[@]}" --publish "$EP" --wait 1 --record "$WORK/rec.h5" --record-mr >/dev/null 2>&1
wait_ok "$LIVE" "mrsim live: $(cat "$WORK/live.err")"
"$BIN/mrsim" --scene "$SCENE" "${SET[@]}" --from "$WORK/rec.h5" --out "$WORK/replay.h5" --threads 1 2>/dev/null
$CHECK equal "$WORK/live.h5" "$WORK/replay.h5"
$MR same_kspace "$WORK/live.h5" "$WORK/replay.h5"
"$BIN/mrsim" --reconstruct "$WORK/live.h5" --out "$WORK/again.h5" 2>/dev/null
$CHECK equal "$WORK/live.h5" "$WORK/again.h5"
$MR same_kspace "$WORK/live.h5" "$WORK/again.h5"

# Bad input: each gives one error line naming the problem, a non-zero exit and no output file.
expect_fail "scene/stream mismatch" "$BIN/mrsim" --scene "$SCENE" "${SET[@]}" --set mr.window_s=3.39e-3 \
  --from "$WORK/rec.h5" --out "$WORK/bad.h5"
expect_stderr "samples per window"
expect_fail "stream too short" "$BIN/mrsim" --scene "$SCENE" "${SET[@]}" --set mr.averages=2 \
  --from "$WORK/rec.h5" --out "$WORK/bad.h5"
expect_stderr "the scene needs 128"
expect_fail "missing --from" "$BIN/mrsim" --scene "$SCENE" --out "$WORK/bad.h5"
expect_stderr "from"
expect_fail "missing recording" "$BIN/mrsim" --scene "$SCENE" --from "$WORK/none.h5" --out "$WORK/bad.h5"
expect_fail "reconstruct a map that is not mrsim's" "$BIN/mrsim" --reconstruct "$WORK/rec.h5" --out "$WORK/bad.h5"
expect_stderr "/mr"
expect_fail "reconstruct with an acquisition key" "$BIN/mrsim" --reconstruct "$WORK/live.h5" \
  --set mr.averages=4 --out "$WORK/bad.h5"
expect_stderr "reconstruct can change only"
$CHECK absent "$WORK/bad.h5"
echo "PASS mrsim_replay"
