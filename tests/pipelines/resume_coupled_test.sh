#!/usr/bin/env bash
# Resume, nothing lost (docs/stream.md, "Checkpoints"), on a coupled DEM-CFD member: the tiny bed
# with a small acquisition (4 lines of 1 average, an excitation every 4 ms; a checkpoint due every
# 3 ms, deferred out of the windows) streamed to mrsim and average. Run uninterrupted; stop all
# three with SIGTERM, and again with SIGKILL, after their 2nd checkpoint; restart each from the
# newest checkpoint all hold (gas, DEM and accumulators) and compare bit for bit.
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
source "$(dirname "$0")/resume_lib.sh"
SCENE="$SRC/tests/pipelines/scenes/coupled_tiny.toml"
"$BIN/simulate" --scene "$SCENE" --pack "$WORK/bed.h5" >/dev/null 2>&1
SCENE_ARGS=(--scene "$SCENE" --set particles.from_file="$WORK/bed.h5" --set mr.averages=1 --set map.nz=4
            --set mr.excitation_interval_s=0.004 --set run.duration_s=0.016 --set output.frames.interval_s=0.001)
EVERY_S=0.003

start_member "$WORK/ref" ref
finish_member
# The checkpoint due at 3 ms falls inside window 0 (0 - 3.38 ms): written at the window's end.
grep -q "checkpoint 1 at t = 0.0033" "$WORK/ref/simulate.log" || fail "checkpoint 1 not deferred: $(grep checkpoint "$WORK/ref/simulate.log")"
resume_case "$WORK/ref" term TERM
resume_case "$WORK/ref" kill KILL
echo "PASS resume_coupled"
