#!/usr/bin/env bash
# The study workflow end to end (pipelines/paper-study.sh -> Snakemake): 2 members of a tiny
# coupled bed, each its own packing, merged, compared, with a noise floor and a report; then an
# interrupted study (Snakemake stopped by SIGTERM while a member runs) finished by the same
# command, and a rerun that has nothing left to do.
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
STUDY=("$SRC/pipelines/paper-study.sh" --scene "$SRC/tests/pipelines/scenes/coupled_tiny.toml"
       --preset "$SRC/tests/pipelines/scenes/study_tiny_preset.toml" --members 2 --cores 2)
export BUILD_DIR="$BUILD"

"${STUDY[@]}" --out "$WORK/study" >"$WORK/study.log" 2>&1 || { cat "$WORK/study.log"; fail "the study failed"; }
$PY "$SRC/tests/pipelines/check_study.py" "$WORK/study"

# Rerunning the finished study does nothing.
"${STUDY[@]}" --out "$WORK/study" >"$WORK/again.log" 2>&1 || { cat "$WORK/again.log"; fail "the rerun failed"; }
grep -q "Nothing to be done" "$WORK/again.log" || { cat "$WORK/again.log"; fail "the rerun of a finished study did work"; }

# Interrupted while a member runs, then finished by the same command (on the same beds, so the
# study starts at its members).
mkdir -p "$WORK/cut/member0" "$WORK/cut/member1"
cp "$WORK/study/member0/bed.h5" "$WORK/cut/member0/"
cp "$WORK/study/member1/bed.h5" "$WORK/cut/member1/"
"${STUDY[@]}" --out "$WORK/cut" >"$WORK/cut.log" 2>&1 &
PIDS+=($!); CUT=$!
wait_for_line "$WORK/cut.log" "rule member:" --pid $CUT --timeout-s 120
kill -TERM $CUT
rc=0; wait $CUT || rc=$?
((rc != 0)) || fail "the interrupted study exited 0"
# Nothing outlives the command: no stage of the cut member still runs (their streams live in
# the member folders, so their command lines name the study folder).
if pgrep -f "$WORK/cut/" >/dev/null; then pgrep -fa "$WORK/cut/" >&2; fail "stages outlived the stopped study"; fi
[[ ! -e $WORK/cut/report.md ]] || fail "an interrupted study left a report"
"${STUDY[@]}" --out "$WORK/cut" >"$WORK/resume.log" 2>&1 || { cat "$WORK/resume.log"; fail "the resumed study failed"; }
[[ -s $WORK/cut/report.md ]] || fail "the resumed study wrote no report"
echo "PASS study_workflow"
