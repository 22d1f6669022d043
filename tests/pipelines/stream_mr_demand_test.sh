#!/usr/bin/env bash
# simulate samples mr windows only for an output that takes them (docs/stream.md, "Sockets"):
# a recording with --record-mr, or a subscriber to mr. The acquisition does not change where one
# exists: mrsim on a live stream (beside a frame-only subscriber, no recording) gives exactly
# the maps and k-space of mrsim on a --record-mr recording made by another run, and its stream
# checks (gaps, end totals) pass. Where nobody takes mr (no outputs, or average alone) every mr
# sample is logged as not sampled, the run's totals are unchanged, and average's live maps equal
# its replay of the recording.
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
MR="$PY $SRC/tests/mrsim/check_mr.py"
SCENE=(--scene "$SRC/tests/mrsim/scenes/kinematic_gulf_stream.toml" --set particles.count=300)
totals() { grep -o '[0-9]* frames, [0-9]* mr samples in [0-9]* windows' "$1"; }
skipped() { sed -nE 's/^simulate: ([0-9]+) mr samples not sampled.*/\1/p' "$1"; }

"$BIN/simulate" "${SCENE[@]}" --record "$WORK/rec.h5" --record-mr >"$WORK/rec.out" 2>"$WORK/rec.err"
[[ -z $(skipped "$WORK/rec.err") ]] || fail "a --record-mr run skipped mr samples: $(cat "$WORK/rec.err")"
"$BIN/mrsim" "${SCENE[@]}" --from "$WORK/rec.h5" --out "$WORK/mr_replay.h5" 2>/dev/null
"$BIN/average" "${SCENE[@]}" --from "$WORK/rec.h5" --out "$WORK/avg_replay.h5" 2>/dev/null
samples=$(totals "$WORK/rec.out" | sed -E 's/.* ([0-9]+) mr samples.*/\1/')
((samples > 0)) || fail "no mr samples in $(cat "$WORK/rec.out")"

# mrsim and a frame-only average on one live stream, nothing recorded.
EP=$(ipc_endpoint both)
"$BIN/mrsim" "${SCENE[@]}" --from "$EP" --out "$WORK/mr_live.h5" --timeout-s 60 2>"$WORK/mr_live.err" &
MRSIM=$!; PIDS+=("$MRSIM")
"$BIN/average" "${SCENE[@]}" --from "$EP" --out "$WORK/avg_live.h5" --timeout-s 60 2>"$WORK/avg_live.err" &
AVG=$!; PIDS+=("$AVG")
"$BIN/simulate" "${SCENE[@]}" --publish "$EP" --wait 2 >"$WORK/both.out" 2>"$WORK/both.err"
wait_ok "$MRSIM" "mrsim live: $(cat "$WORK/mr_live.err")"
wait_ok "$AVG" "average live: $(cat "$WORK/avg_live.err")"
[[ -z $(skipped "$WORK/both.err") ]] || fail "mr samples skipped with mrsim subscribed: $(cat "$WORK/both.err")"
$CHECK equal "$WORK/mr_live.h5" "$WORK/mr_replay.h5"
$MR same_kspace "$WORK/mr_live.h5" "$WORK/mr_replay.h5"
$CHECK equal "$WORK/avg_live.h5" "$WORK/avg_replay.h5"

# average alone: it subscribes to frames, so no mr sample is built.
EP=$(ipc_endpoint frames)
"$BIN/average" "${SCENE[@]}" --from "$EP" --out "$WORK/avg_only.h5" --timeout-s 60 2>"$WORK/avg_only.err" &
AVG=$!; PIDS+=("$AVG")
"$BIN/simulate" "${SCENE[@]}" --publish "$EP" --wait 1 >"$WORK/frames.out" 2>"$WORK/frames.err"
wait_ok "$AVG" "average alone: $(cat "$WORK/avg_only.err")"
[[ $(skipped "$WORK/frames.err") == "$samples" ]] || fail "average alone: expected $samples skipped: $(cat "$WORK/frames.err")"
$CHECK equal "$WORK/avg_only.h5" "$WORK/avg_replay.h5"

# No outputs, and a recording of frames only: nothing takes mr.
"$BIN/simulate" "${SCENE[@]}" >"$WORK/none.out" 2>"$WORK/none.err"
"$BIN/simulate" "${SCENE[@]}" --record "$WORK/frames_only.h5" >"$WORK/frec.out" 2>"$WORK/frec.err"
for run in none frec frames; do
  [[ $(skipped "$WORK/$run.err") == "$samples" ]] || fail "$run: expected $samples skipped: $(cat "$WORK/$run.err")"
  [[ $(totals "$WORK/$run.out") == "$(totals "$WORK/rec.out")" ]] || fail "$run: totals $(totals "$WORK/$run.out")"
done
echo "PASS stream_mr_demand"
