#!/usr/bin/env bash
# The whole run's /diagnostics of a recorded member (pipelines/study/run-member.sh with RECORD=1,
# pipelines/study/member_diagnostics.py), on the coupled tiny bed: a member stopped with SIGTERM
# and one killed with SIGKILL, each after its 2nd checkpoint and then resumed, leave their
# recording in pieces; the diagnostics.csv joined from them equals the uninterrupted member's,
# every column but the wall-clock steps_per_second, frame for frame. Pieces that miss frames, or a
# run that has not finished, give no CSV and exit 3. A finished member run again resumes and
# gives the same results.
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
SCENE="$SRC/tests/pipelines/scenes/coupled_tiny.toml"
"$BIN/simulate" --scene "$SCENE" --pack "$WORK/bed.h5" >/dev/null 2>&1
SETS=(--set mr.averages=1 --set map.nz=4 --set mr.excitation_interval_s=0.004 --set output.frames.interval_s=0.001)
member() {  # member DIR: run-member.sh on the packed bed, stderr to DIR.log
  mkdir -p "$1"
  ln -sf "$WORK/bed.h5" "$1/bed.h5"
  RECORD=1 PYTHON="$PY" CHECKPOINT_S=0.003 "$SRC/pipelines/study/run-member.sh" "$BIN" "$1" 1 0 1 \
    --scene "$SCENE" "${SETS[@]}" >"$1.out" 2>>"$1.log"
}
# stop DIR SIGNAL: starts the member in a session of its own (as a workflow manager or a batch
# system would) and signals its whole process group once simulate has logged its 2nd checkpoint;
# the member must not have finished.
stop() {
  local dir=$1 sig=$2 m
  mkdir -p "$dir"
  ln -sf "$WORK/bed.h5" "$dir/bed.h5"
  RECORD=1 PYTHON="$PY" CHECKPOINT_S=0.003 setsid "$SRC/pipelines/study/run-member.sh" "$BIN" "$dir" 1 0 1 \
    --scene "$SCENE" "${SETS[@]}" >"$dir.out" 2>>"$dir.log" &
  m=$!
  PIDS+=("$m")
  wait_for_line "$dir.log" "^simulate: checkpoint 2 at t = " --pid "$m"
  kill -"$sig" -- -"$m" || fail "$sig: the member finished before it was stopped"
  if wait "$m"; then fail "$sig: the member finished before it was stopped"; fi
  # Every stage of the group has exited (a stage still writing would hold its files).
  $PY -c 'import os, sys, time
deadline = time.monotonic() + 60
while time.monotonic() < deadline:
    try:
        os.killpg(int(sys.argv[1]), 0)
    except ProcessLookupError:
        sys.exit(0)
    time.sleep(0.05)
sys.exit("a stage of the stopped member is still running")' "$m" || fail "$sig: the stopped member did not end"
  [[ ! -e $dir/diagnostics.csv && ! -e $dir/timing.txt ]] || fail "$sig: the stopped member wrote its results"
}
without_rate() {  # the CSV without the wall-clock column
  $PY -c 'import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert rows, "no rows"
for r in rows:
    r.pop("steps_per_second", None)
    print(",".join(f"{k}={r[k]}" for k in sorted(r)))' "$1"
}

member "$WORK/ref" || { cat "$WORK/ref.log" >&2; fail "the uninterrupted member failed"; }
[[ -e $WORK/ref/recording.h5 ]] || fail "the uninterrupted member has no recording.h5"
without_rate "$WORK/ref/diagnostics.csv" >"$WORK/ref.rows"
frames=$(wc -l <"$WORK/ref.rows")
((frames >= 10)) || fail "only $frames frames recorded"
grep -q "pressure_drop=" "$WORK/ref.rows" || fail "the diagnostics lack the gas's pressure drop"

for sig in TERM KILL; do
  dir=$WORK/stopped_$sig
  stop "$dir" "$sig"
  member "$dir" || { tail -5 "$dir.log" >&2; fail "$sig: the member did not resume"; }
  grep -q "member.sh: resuming .* from checkpoint" "$dir.log" || fail "$sig: the member did not resume"
  ls "$dir"/recording.from-checkpoint-*.h5 >/dev/null 2>&1 || fail "$sig: no continuation recording"
  [[ ! -e $dir/recording.h5 ]] || fail "$sig: a resumed member wrote recording.h5"
  grep -q "from 2 piece(s)" "$dir.out" || fail "$sig: the diagnostics were not joined from 2 pieces: $(cat "$dir.out")"
  without_rate "$dir/diagnostics.csv" >"$dir.rows"
  cmp -s "$WORK/ref.rows" "$dir.rows" || { diff "$WORK/ref.rows" "$dir.rows" | head -5 >&2; fail "$sig: the joined diagnostics differ"; }
  echo "ok: $sig: $frames frames joined from the stopped run and its continuation, as uninterrupted"
done

# A finished member run again, its results removed (as a workflow does when a later step fails):
# it resumes from the last checkpoint message, where the stages' states are, not from simulate's
# end-of-run checkpoint, and gives the same maps and diagnostics; a second rerun does the same,
# so the rerun's own end-of-run checkpoint has not displaced that message's checkpoint.
member "$WORK/rerun" || fail "the member to be rerun failed"
for round in 1 2; do
  rm "$WORK/rerun"/{mr.h5,average.h5,timing.txt,diagnostics.csv}
  member "$WORK/rerun" || { grep -E "error|resuming" "$WORK/rerun.log" >&2; fail "rerun $round of a finished member failed"; }
  grep -c "member.sh: resuming .* from checkpoint" "$WORK/rerun.log" | grep -qx "$round" \
    || fail "rerun $round of a finished member did not resume from a checkpoint"
  for f in mr.h5 average.h5; do $CHECK equal "$WORK/ref/$f" "$WORK/rerun/$f" >/dev/null; done
  without_rate "$WORK/rerun/diagnostics.csv" >"$WORK/rerun.rows"
  cmp -s "$WORK/ref.rows" "$WORK/rerun.rows" || fail "rerun $round: the diagnostics differ"
done
echo "ok: a finished member run twice more resumes from its last checkpoint message, same results"
# simulate alone restarted from that end-of-run checkpoint (it lies inside the last mr window:
# the last step's events are sent again) finishes; recording the mr windows from there is refused
# with one line, since a recorded window starts at its first sample.
RUN_SETS=(--scene "$SCENE" "${SETS[@]}" --set study.members=1 --set study.member=0
          --set "particles.from_file=$WORK/rerun/bed.h5" --set run.stop_after_mr=true
          --restart "$WORK/rerun/simulate_checkpoint.h5")
"$BIN/simulate" "${RUN_SETS[@]}" >/dev/null 2>"$WORK/tail.err" || fail "a restart from the end of the run failed: $(tail -1 "$WORK/tail.err")"
expect_fail "--record-mr from inside a window" "$BIN/simulate" "${RUN_SETS[@]}" --record "$WORK/tail.h5" --record-mr
grep -q "simulate_checkpoint.h5: the end of a run inside an mr window .*--record-mr cannot start" "$WORK/last.err" \
  || fail "--record-mr from inside a window: $(cat "$WORK/last.err")"
[[ ! -e $WORK/tail.h5 ]] || fail "the refused run left a recording"
echo "ok: simulate restarts from the end-of-run checkpoint; --record-mr there is refused"

# Without the stopped run's own recording the first frames are in no piece.
mkdir -p "$WORK/gap"
cp "$WORK/stopped_TERM"/recording.from-checkpoint-*.h5 "$WORK/gap/"
rc=0
$PY "$SRC/pipelines/study/member_diagnostics.py" "$WORK/gap" --out "$WORK/gap/diagnostics.csv" 2>"$WORK/gap.err" || rc=$?
((rc == 3)) && grep -q "no recording" "$WORK/gap.err" || fail "no first recording: expected exit 3, got $rc: $(cat "$WORK/gap.err")"
# Two runs that start at the same frame (a run resumed again before it recorded a new frame):
# the latest run's piece is the last, whatever the names' order. Here an unfinished continuation
# from checkpoint 1 starts where the finished one from the later checkpoint does.
mkdir -p "$WORK/same_start"
cp "$WORK/stopped_TERM"/recording.partial.h5 "$WORK/stopped_TERM"/recording.from-checkpoint-*.h5 "$WORK/same_start/"
later=$(ls "$WORK/same_start"/recording.from-checkpoint-*.h5)
[[ $later =~ from-checkpoint-([0-9]+)\.h5$ ]] && ((BASH_REMATCH[1] > 1)) || fail "same start: expected a continuation from a checkpoint after 1: $later"
$PY -c 'import h5py, shutil, sys
shutil.copy(sys.argv[1], sys.argv[2])
with h5py.File(sys.argv[2], "r+") as f:
    f.attrs["complete"] = 0' "$later" "$WORK/same_start/recording.from-checkpoint-1.partial.h5"
$PY "$SRC/pipelines/study/member_diagnostics.py" "$WORK/same_start" --out "$WORK/same_start/diagnostics.csv" \
  >"$WORK/same_start.out" 2>&1 || fail "same start: $(cat "$WORK/same_start.out")"
without_rate "$WORK/same_start/diagnostics.csv" >"$WORK/same_start.rows"
cmp -s "$WORK/ref.rows" "$WORK/same_start.rows" || fail "same start: the joined diagnostics differ"
echo "ok: two continuations from the same frame: the latest run's piece ends the member"
# Two runs from the same checkpoint (an attempt that failed, then one that finished): the
# finished one ends the member.
rm "$WORK/same_start/recording.from-checkpoint-1.partial.h5" "$WORK/same_start/diagnostics.csv"
$PY -c 'import h5py, shutil, sys
shutil.copy(sys.argv[1], sys.argv[1].replace(".h5", ".partial.h5"))
with h5py.File(sys.argv[1].replace(".h5", ".partial.h5"), "r+") as f:
    f.attrs["complete"] = 0' "$later"
$PY "$SRC/pipelines/study/member_diagnostics.py" "$WORK/same_start" --out "$WORK/same_start/diagnostics.csv" \
  >"$WORK/same_start.out" 2>&1 || fail "same checkpoint: $(cat "$WORK/same_start.out")"
without_rate "$WORK/same_start/diagnostics.csv" >"$WORK/same_start.rows"
cmp -s "$WORK/ref.rows" "$WORK/same_start.rows" || fail "same checkpoint: the joined diagnostics differ"
echo "ok: two runs from the same checkpoint: the finished one ends the member"

# A member that has not finished: its last piece is not complete.
mkdir -p "$WORK/unfinished"
cp "$WORK/stopped_TERM/recording.partial.h5" "$WORK/unfinished/"
rc=0
$PY "$SRC/pipelines/study/member_diagnostics.py" "$WORK/unfinished" --out "$WORK/unfinished/d.csv" 2>"$WORK/unf.err" || rc=$?
((rc == 3)) && grep -q "not complete" "$WORK/unf.err" && [[ ! -e $WORK/unfinished/d.csv ]] \
  || fail "an unfinished member: expected exit 3 and no CSV, got $rc: $(cat "$WORK/unf.err")"
echo "PASS member_diagnostics"
