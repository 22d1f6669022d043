#!/usr/bin/env bash
# Resume, nothing lost (docs/stream.md, "Checkpoints"), on a kinematic member: the pulsed field
# (2000 particles, 32 lines) streamed to mrsim and average with a checkpoint due every 0.022 s
# (inside mr windows: each is deferred to its window's end). Run uninterrupted; then stop all three stages with
# SIGTERM, and again with SIGKILL, after their 2nd checkpoint, restart each from the newest
# checkpoint all hold, and compare k-space and maps bit for bit; the same through
# pipelines/member.sh, stopped and run again. Then the refusals: a state of
# another scene, and a stream that does not continue where the state ends.
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
source "$(dirname "$0")/resume_lib.sh"
SCENE="$SRC/tests/mrsim/scenes/kinematic_pulsed.toml"
SETS=(--set particles.count=2000 --set map.nz=32 --set run.duration_s=0.4)  # 32 windows, 41 frames
SCENE_ARGS=(--scene "$SCENE" "${SETS[@]}")
EVERY_S=0.022

start_member "$WORK/ref" ref
finish_member
# Due at 0.022 s, inside window 2 (0.02 - 0.02338 s): written before the next event, at 0.03 s.
grep -q "checkpoint 1 at t = 0.03 s" "$WORK/ref/simulate.log" || fail "the checkpoint due at 0.022 s was not deferred to the end of its window: $(grep checkpoint "$WORK/ref/simulate.log")"
resume_case "$WORK/ref" term TERM
resume_case "$WORK/ref" kill KILL

# The one command: pipelines/member.sh runs a member; stopped with SIGTERM after every stage's 2nd
# checkpoint, the same command resumes all three. It records (RECORD=1): the stopped run's
# recording and the resumed run's continuation together hold the uninterrupted recording's frames.
"$BIN/simulate" "${SCENE_ARGS[@]}" --record "$WORK/uninterrupted.h5" >/dev/null 2>&1
member() { RECORD=1 BUILD_DIR="$BUILD" PYTHON="$PY" CHECKPOINT_S=$EVERY_S exec "$SRC/pipelines/member.sh" "$SCENE" "$WORK/script" "${SETS[@]}" 2>>"$WORK/script.log"; }
member &  # exec: $! is member.sh itself
M=$!
PIDS+=("$M")
for stage in simulate mrsim average; do wait_for_line "$WORK/script.log" "^$stage: checkpoint 2 at t = " --pid "$M"; done
kill -TERM "$M" || fail "member.sh finished before it was stopped"
if wait "$M"; then fail "member.sh finished before it was stopped"; fi
(member) || { tail -5 "$WORK/script.log" >&2; fail "member.sh did not resume to the end"; }
grep -q "member.sh: resuming .*/script from checkpoint [2-9]" "$WORK/script.log" || fail "member.sh did not resume"
same_results "$WORK/ref" "$WORK/script"
CONT=$(ls "$WORK"/script/recording.from-checkpoint-*.h5) || fail "member.sh did not record the resumed run"
$PY - "$WORK/uninterrupted.h5" "$WORK/script/recording.partial.h5" "$CONT" <<'PYEOF'
import sys, h5py, numpy as np
whole, stopped, cont = (h5py.File(p, "r") for p in sys.argv[1:])
k = int(cont.attrs["continues_run_from_frame"])
n = whole["frames/time"].shape[0]
assert cont["end"].attrs["frames"] == n - k == cont["frames/time"].shape[0], (k, n, cont["end"].attrs["frames"])
assert cont["frames/time"][0] == cont.attrs["continues_run_from_time_s"], cont["frames/time"][0]
assert stopped["frames/time"].shape[0] >= k, (stopped["frames/time"].shape, k)
for name in ("time", "position", "velocity"):
    assert np.array_equal(whole["frames/" + name][k:], cont["frames/" + name][:]), name
    assert np.array_equal(whole["frames/" + name][:k], stopped["frames/" + name][:k]), name
print(f"ok: frames 0-{k - 1} in the stopped recording, {k}-{n - 1} in the continuation, bit for bit")
PYEOF
expect_fail "a continuation recording" "$BIN/average" "${SCENE_ARGS[@]}" --from "$CONT" --out "$WORK/c.h5"
expect_stderr "continues a resumed run from t = "
expect_stderr "replay it with --accept-partial"

# Refusals: a state saved for another scene; a stream that starts over instead of continuing.
expect_fail "state of another scene" "$BIN/mrsim" "${SCENE_ARGS[@]}" --set mr.seed=5 --from "$(ipc_endpoint none)" \
  --out "$WORK/x.h5" --restart "$WORK/ref/mrsim_state.h5"
expect_stderr "mrsim_state.h5: saved for another scene"
expect_stderr "saved for another scene (mr.seed is .seed = 1. there, .seed = 5. here)"
expect_fail "restart at a checkpoint neither file holds" "$BIN/average" "${SCENE_ARGS[@]}" --from "$(ipc_endpoint none)" \
  --out "$WORK/x.h5" --restart "$WORK/term/average_state.h5" --restart-checkpoint 1
expect_stderr "restart-checkpoint 1"
EP=$(ipc_endpoint fresh)
"$BIN/average" "${SCENE_ARGS[@]}" --from "$EP" --out "$WORK/x.h5" --timeout-s 60 --restart "$WORK/term/average_state.h5" \
  2>"$WORK/fresh_average.log" &
AV=$!
PIDS+=("$AV")
wait_for_line "$WORK/fresh_average.log" "subscribed to" --pid "$AV"
"$BIN/simulate" "${SCENE_ARGS[@]}" --publish "$EP" --wait 1 --set run.duration_s=0.05 --set map.nz=2 \
  >/dev/null 2>"$WORK/fresh_simulate.log" || true
rc=0
wait "$AV" || rc=$?
((rc == 4)) || fail "average on a stream that starts over: expected exit 4 (ProtocolError), got $rc"
grep -q "frame message #0: out of order .*the restarted state continues the stream at #" "$WORK/fresh_average.log" ||
  fail "average did not name the stream position: $(cat "$WORK/fresh_average.log")"

# A recording cut short by SIGTERM keeps its frames as rec.partial.h5, marked incomplete: refused
# by readers unless they accept a partial recording, then replayed as far as it goes.
"$BIN/simulate" "${SCENE_ARGS[@]}" --set run.duration_s=3 --record "$WORK/rec.h5" --checkpoint "$WORK/rec_checkpoint.h5" \
  --checkpoint-interval-s "$EVERY_S" >/dev/null 2>"$WORK/rec.log" &
SIM=$!
PIDS+=("$SIM")
wait_for_line "$WORK/rec.log" "checkpoint 2 at t = " --pid "$SIM"
kill -TERM "$SIM" || fail "the recording run finished before it was stopped"
if wait "$SIM"; then fail "the recording run finished before it was stopped"; fi
[[ ! -e $WORK/rec.h5 && -e $WORK/rec.partial.h5 ]] || fail "SIGTERM: expected rec.partial.h5 and no rec.h5"
expect_fail "a partial recording" "$BIN/average" "${SCENE_ARGS[@]}" --set run.duration_s=3 --from "$WORK/rec.partial.h5" --out "$WORK/p.h5"
expect_stderr "rec.partial.h5: incomplete recording (simulate: stopped by signal"
expect_stderr "replay it with --accept-partial"
"$BIN/average" "${SCENE_ARGS[@]}" --set run.duration_s=3 --from "$WORK/rec.partial.h5" --out "$WORK/p.h5" --accept-partial 2>"$WORK/p.log" >/dev/null
grep -q "rec.partial.h5: incomplete recording .*it holds [1-9][0-9]* frames" "$WORK/p.log" || fail "no holdings line: $(cat "$WORK/p.log")"
$PY -c "import h5py, sys; n = h5py.File(sys.argv[1], 'r')['maps'].attrs['frames']; assert 5 <= n < 301, n  # frames 0, 0.01, ..., 0.04 precede checkpoint 2" "$WORK/p.h5"
echo "PASS resume_kinematic"
