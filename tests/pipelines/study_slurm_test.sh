#!/usr/bin/env bash
# The study workflow through Slurm (pipelines/paper-study.sh --slurm, docs/study.md "Clusters"):
# a one-node cluster of this machine (scripts/slurm-local.sh) runs the same tiny 2-member study as
# study_workflow_test.sh, with each pack and member as its own Slurm job and the merges, compare
# and report where Snakemake runs; then the cluster is stopped. Needs root and the Debian
# packages slurm-wlm and munge (WITH_SLURM=1 scripts/setup.sh).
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
# munged requires every folder above its socket to be searchable by all users.
chmod 755 "$WORK"
eval "$("$LOCAL" start "$CLUSTER")"
[[ $SLURM_CONF == "$CLUSTER/slurm.conf" ]] || fail "slurm-local.sh start printed SLURM_CONF=$SLURM_CONF"
pids_before=$("$LOCAL" status "$CLUSTER" | grep running)
"$LOCAL" start "$CLUSTER" >/dev/null 2>&1 || fail "a second slurm-local.sh start failed"
[[ $("$LOCAL" status "$CLUSTER" | grep running) == "$pids_before" ]] || fail "a second start restarted daemons"

# No USER in the environment (as under cron or some CI runners): paper-study.sh provides it.
# Status checked every second instead of the profile's 30 s, so the test takes minutes.
env -u USER BUILD_DIR="$BUILD" "$SRC/pipelines/paper-study.sh" \
  --scene "$SRC/tests/pipelines/scenes/coupled_tiny.toml" \
  --preset "$SRC/tests/pipelines/scenes/study_tiny_preset.toml" --members 2 --cores 2 --slurm \
  --out "$WORK/study" -- --default-resources slurm_partition=local --max-status-checks-per-second 1 \
  >"$WORK/study.log" 2>&1 || { cat "$WORK/study.log"; fail "the study through Slurm failed"; }
$PY "$SRC/tests/pipelines/check_study.py" "$WORK/study"

# Every pack and member went through Slurm: Snakemake named its Slurm job, the cluster's job
# record says that job completed on this node under the rule's name, and the job's own log holds
# that rule's run; the cheap rules ran locally.
mapfile -t submitted < <(sed -nE 's/^Job [0-9]+ has been submitted with SLURM jobid ([0-9]+) .*/\1/p' "$WORK/study.log")
((${#submitted[@]} == 4)) || { cat "$WORK/study.log"; fail "expected 4 Slurm jobs (2 packs, 2 members), Snakemake submitted ${#submitted[@]}"; }
declare -A rules=()
for id in "${submitted[@]}"; do
  record=$(grep -E "^JobId=$id " "$CLUSTER/log/jobcomp.txt") || fail "Slurm has no record of job $id"
  [[ $record == *" JobState=COMPLETED "* ]] || fail "Slurm job $id did not complete: $record"
  rule=$(sed -nE 's/.* Name=snakejob_([a-z_]+)_[0-9]+ .*/\1/p' <<<"$record")
  [[ $rule == pack || $rule == member ]] || fail "Slurm job $id ran '$rule', not a pack or member: $record"
  grep -q "^rule $rule:" "$WORK/study/.snakemake/slurm_logs/rule_$rule/$id.log" ||
    fail "the log of Slurm job $id lacks its rule $rule"
  rules[$rule]=$((${rules[$rule]:-0} + 1))
done
[[ ${rules[pack]:-0} == 2 && ${rules[member]:-0} == 2 ]] || fail "Slurm ran ${rules[pack]:-0} packs and ${rules[member]:-0} members, expected 2 of each"
for rule in merge half compare noise_floor report; do
  grep -q "^localrule $rule:" "$WORK/study.log" || fail "rule $rule did not run locally"
done
echo "Slurm jobs ${submitted[*]}: 2 packs and 2 members completed"

# Stopped while its jobs run, the study cancels them (scancel): none is left in the queue. The
# members run 30 s of coupled time here, far longer than the test waits.
BUILD_DIR="$BUILD" "$SRC/pipelines/paper-study.sh" \
  --scene "$SRC/tests/pipelines/scenes/coupled_tiny.toml" \
  --preset "$SRC/tests/pipelines/scenes/study_tiny_preset.toml" --members 2 --cores 2 --slurm \
  --set run.duration_s=30 --out "$WORK/stopped" -- --default-resources slurm_partition=local \
  --max-status-checks-per-second 1 >"$WORK/stopped.log" 2>&1 &
STUDY=$!
PIDS+=("$STUDY")
wait_for_line "$WORK/stopped.log" "has been submitted with SLURM jobid" --pid "$STUDY"
mapfile -t queued < <(squeue -h -o %i)
((${#queued[@]})) || fail "no job in the queue after Snakemake submitted one"
kill -TERM "$STUDY"
if wait "$STUDY"; then fail "the stopped study exited 0"; fi
# Each job that was queued when the study was stopped ended cancelled, not completed: Slurm's job
# record (a line of jobcomp.txt, written when slurmd has ended the job) says so. Then no job of
# the study is left in the queue.
for id in "${queued[@]}"; do
  wait_for_line "$CLUSTER/log/jobcomp.txt" "^JobId=$id "
  record=$(grep -E "^JobId=$id " "$CLUSTER/log/jobcomp.txt")
  [[ $record == *" JobState=CANCELLED"* ]] || fail "the stopped study's job $id was not cancelled: $record"
done
left=$(squeue -h -o "%i %j %T")
[[ -z $left ]] || fail "the stopped study left Slurm jobs behind: $left"
echo "stopped study: its Slurm jobs ${queued[*]} were cancelled"

"$LOCAL" stop "$CLUSTER"
if "$LOCAL" status "$CLUSTER" >"$WORK/status.txt"; then cat "$WORK/status.txt"; fail "the cluster still runs after stop"; fi
[[ $(grep -c ": not running" "$WORK/status.txt") == 3 ]] || { cat "$WORK/status.txt"; fail "a daemon outlived stop"; }
echo "PASS study_slurm"
