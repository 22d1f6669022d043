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
for f in report.md table5.csv noise_floor.csv mr.h5 average.h5 member0/bed.h5 member1/bed.h5; do
  [[ -s $WORK/study/$f ]] || fail "the study did not write $f"
done
$PY - "$WORK/study" <<'PYEOF'
import csv, sys, h5py
d = sys.argv[1]
rows = list(csv.DictReader(open(f"{d}/table5.csv")))
methods = [r["method"] for r in rows]
want = ["frame1", "frame2", "particle_gaussian", "particle_tophat", "particle_volume_gaussian"]
assert sorted(methods) == want, f"table5.csv rows {methods}, expected {want}"
assert len({r["pixels"] for r in rows}) == 1, f"rows use different pixel sets: {[r['pixels'] for r in rows]}"
noise = [r["method"] for r in csv.DictReader(open(f"{d}/noise_floor.csv"))]
assert sorted(noise) == sorted(want + ["mr_type"]), f"noise_floor.csv rows {noise}"
# The merged acquisition holds both members: every line visited mr.averages times.
with h5py.File(f"{d}/mr.h5", "r") as f:
    s = f["study"].attrs
    assert s["members"] == 2 and s["all_members_held"] == 1, dict(s)
# The two members packed different beds (particles.seed differs).
with h5py.File(f"{d}/member0/bed.h5", "r") as a, h5py.File(f"{d}/member1/bed.h5", "r") as b:
    assert not (a["state/position"][()] == b["state/position"][()]).all(), "both members packed the same bed"
report = open(f"{d}/report.md").read()
for part in ("Table 5", "frame 1", "paper", "noise floor", "members: 2", "wall time", "figures/"):
    assert part in report, f"report.md lacks '{part}'"
print("study outputs ok:", ", ".join(f"{r['method']} {float(r['squared_difference_m2_s2']):.3g}" for r in rows))
PYEOF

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
