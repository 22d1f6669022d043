#!/usr/bin/env bash
# The study workflow through Slurm (pipelines/paper-study.sh --slurm, docs/study.md "Clusters"):
# a one-node cluster of this machine (scripts/slurm-local.sh) runs the same tiny 2-member study as
# study_workflow_test.sh, with each pack and member as its own Slurm job and the merges, compare
# and report where Snakemake runs; then the cluster is stopped. Needs root and the Debian
# packages slurm-wlm and munge (WITH_SLURM=1 scripts/setup.sh).
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
source "$(dirname "$0")/slurm_lib.sh"
slurm_start
[[ $SLURM_CONF == "$CLUSTER/slurm.conf" ]] || fail "slurm-local.sh start printed SLURM_CONF=$SLURM_CONF"
pids_before=$("$SLURM_LOCAL" status "$CLUSTER" | grep running)
"$SLURM_LOCAL" start "$CLUSTER" >/dev/null 2>&1 || fail "a second slurm-local.sh start failed"
[[ $("$SLURM_LOCAL" status "$CLUSTER" | grep running) == "$pids_before" ]] || fail "a second start restarted daemons"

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
slurm_jobs "$WORK/study.log" "$WORK/study"
((${#SUBMITTED[@]} == 4)) || { cat "$WORK/study.log"; fail "expected 4 Slurm jobs (2 packs, 2 members), Snakemake submitted ${#SUBMITTED[@]}"; }
[[ ${JOBS_OF_RULE[pack]:-0} == 2 && ${JOBS_OF_RULE[member]:-0} == 2 ]] ||
  fail "Slurm ran ${JOBS_OF_RULE[pack]:-0} packs and ${JOBS_OF_RULE[member]:-0} members, expected 2 of each"
slurm_ran_locally "$WORK/study.log" merge half compare noise_floor report
echo "Slurm jobs ${SUBMITTED[*]}: 2 packs and 2 members completed"

# Stopped while its jobs run, the study cancels them (scancel): none is left in the queue. The
# members run 30 s of coupled time here, far longer than the test waits.
BUILD_DIR="$BUILD" "$SRC/pipelines/paper-study.sh" \
  --scene "$SRC/tests/pipelines/scenes/coupled_tiny.toml" \
  --preset "$SRC/tests/pipelines/scenes/study_tiny_preset.toml" --members 2 --cores 2 --slurm \
  --set run.duration_s=30 --out "$WORK/stopped" -- --default-resources slurm_partition=local \
  --max-status-checks-per-second 1 >"$WORK/stopped.log" 2>&1 &
STUDY=$!
PIDS+=("$STUDY")
slurm_stop_cancels "$STUDY" "$WORK/stopped.log"
echo "stopped study: its Slurm jobs ${CANCELLED[*]} were cancelled"

"$SLURM_LOCAL" stop "$CLUSTER"
if "$SLURM_LOCAL" status "$CLUSTER" >"$WORK/status.txt"; then cat "$WORK/status.txt"; fail "the cluster still runs after stop"; fi
[[ $(grep -c ": not running" "$WORK/status.txt") == 3 ]] || { cat "$WORK/status.txt"; fail "a daemon outlived stop"; }
echo "PASS study_slurm"
