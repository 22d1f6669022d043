#!/usr/bin/env bash
# The accuracy-cost workflow through Slurm (pipelines/accuracy-cost.sh --slurm,
# docs/accuracy-cost.md): a one-node cluster of this machine (scripts/slurm-local.sh) runs the
# tiny coupled bed with the two knob settings of accuracy_cost_test.sh. Each pack and each run is
# its own Slurm job; `sharing`, the deviations and the table run where Snakemake runs; the CSV has
# a row per run. Then a workflow stopped while its jobs run cancels them, and the cluster is
# stopped. Needs root and the Debian packages slurm-wlm and munge (WITH_SLURM=1 scripts/setup.sh).
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
for exe in munged mungekey slurmctld slurmd sbatch sinfo; do
  command -v "$exe" >/dev/null ||
    fail "'$exe' not found: this test needs the Debian packages slurm-wlm and munge (WITH_SLURM=1 scripts/setup.sh)"
done
[[ $(id -u) -eq 0 ]] || fail "this test starts slurmd, which needs root"

CLUSTER=$WORK/slurm
LOCAL="$SRC/scripts/slurm-local.sh"
trap '"$LOCAL" stop "$CLUSTER" || true; cleanup' EXIT
chmod 755 "$WORK"  # munged requires every folder above its socket to be searchable by all users
eval "$("$LOCAL" start "$CLUSTER")"
ACC=(--scene "$SRC/tests/pipelines/scenes/coupled_tiny.toml"
     --preset "$SRC/tests/pipelines/scenes/accuracy_tiny_preset.toml" --cores 2 --members 2 --slurm)
SNAKE=(--default-resources slurm_partition=local --max-status-checks-per-second 1)

env -u USER BUILD_DIR="$BUILD" "$SRC/pipelines/accuracy-cost.sh" "${ACC[@]}" --only "gas2_refresh10 mr_no_t2star" \
  --out "$WORK/acc" -- "${SNAKE[@]}" >"$WORK/acc.log" 2>&1 || { cat "$WORK/acc.log"; fail "accuracy-cost.sh --slurm failed"; }
$PY - "$WORK/acc/accuracy.csv" <<'PYEOF'
import csv, math, sys
rows = {(r["run"], r["bed"]): r for r in csv.DictReader(open(sys.argv[1]))}
assert set(rows) == {("reference", "bed0"), ("reference", "bed1"), ("gas2_refresh10", "bed0"),
                     ("mr_no_t2star", "bed0")}, sorted(rows)
assert all(float(rows[("reference", "bed0")][f"d2_{m}_m2_s2"]) == 0.0 for m in ["mr_type", "frame1"])
for key, r in rows.items():
    assert math.isfinite(float(r["pressure_drop_mean_pa"])) and float(r["wall_h_per_simulated_s"]) > 0, key
print("ok: accuracy.csv has its 4 rows")
PYEOF

# Which jobs went through Slurm: Snakemake named each Slurm job, the cluster's record says it
# completed under the rule's name, and its log holds that rule's run.
mapfile -t submitted < <(sed -nE 's/^Job [0-9]+ has been submitted with SLURM jobid ([0-9]+) .*/\1/p' "$WORK/acc.log")
declare -A rules=()
for id in "${submitted[@]}"; do
  record=$(grep -E "^JobId=$id " "$CLUSTER/log/jobcomp.txt") || fail "Slurm has no record of job $id"
  [[ $record == *" JobState=COMPLETED "* ]] || fail "Slurm job $id did not complete: $record"
  rule=$(sed -nE 's/.* Name=snakejob_([a-z_]+)_[0-9]+ .*/\1/p' <<<"$record")
  grep -q "^rule $rule:" "$WORK/acc/.snakemake/slurm_logs/rule_$rule/$id.log" || fail "the log of Slurm job $id lacks its rule $rule"
  rules[$rule]=$((${rules[$rule]:-0} + 1))
done
# 2 packs; 4 runs: the reference on both beds and gas2_refresh10 simulate, mr_no_t2star's job
# links the reference's variant (it shares the reference's simulation).
[[ ${rules[pack]:-0} == 2 && ${rules[run]:-0} == 4 && ${#submitted[@]} == 6 ]] ||
  { cat "$WORK/acc.log"; fail "Slurm ran ${rules[pack]:-0} packs and ${rules[run]:-0} runs of ${#submitted[@]} jobs, expected 2 and 4 of 6"; }
for rule in sharing deviations table; do
  grep -qE "^local(rule|checkpoint) $rule:" "$WORK/acc.log" || fail "rule $rule did not run locally"
done
echo "ok: Slurm jobs ${submitted[*]}: 2 packs and 4 runs completed; sharing, deviations and table ran locally"

# Stopped while its jobs run, the workflow cancels them: a knob of 400 averages runs far longer
# than the test waits.
printf '[slow]\n"mr.averages" = 400\n' >"$WORK/slow.toml"
BUILD_DIR="$BUILD" "$SRC/pipelines/accuracy-cost.sh" "${ACC[@]}" --knobs "$WORK/slow.toml" --out "$WORK/stopped" \
  -- "${SNAKE[@]}" >"$WORK/stopped.log" 2>&1 &
RUN=$!
PIDS+=("$RUN")
wait_for_line "$WORK/stopped.log" "has been submitted with SLURM jobid" --pid "$RUN"
mapfile -t queued < <(squeue -h -o %i)
((${#queued[@]})) || fail "no job in the queue after Snakemake submitted one"
kill -TERM "$RUN"
if wait "$RUN"; then fail "the stopped workflow exited 0"; fi
for id in "${queued[@]}"; do
  wait_for_line "$CLUSTER/log/jobcomp.txt" "^JobId=$id "
  record=$(grep -E "^JobId=$id " "$CLUSTER/log/jobcomp.txt")
  [[ $record == *" JobState=CANCELLED"* ]] || fail "the stopped workflow's job $id was not cancelled: $record"
done
left=$(squeue -h -o "%i %j %T")
[[ -z $left ]] || fail "the stopped workflow left Slurm jobs behind: $left"
echo "ok: stopped, the workflow cancelled its Slurm jobs ${queued[*]}"
echo "PASS accuracy_slurm"
