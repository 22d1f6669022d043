# Shared by the workflow tests through Slurm (study_slurm_test.sh, accuracy_slurm_test.sh): a
# one-node cluster of this machine (scripts/slurm-local.sh) and the checks of what went through
# it. Source after lib.sh. Needs root and the Debian packages slurm-wlm and munge
# (WITH_SLURM=1 scripts/setup.sh).

# slurm_start: starts the cluster in $WORK/slurm (CLUSTER), stopped again when the test exits.
slurm_start() {
  local exe
  for exe in munged mungekey slurmctld slurmd sbatch sinfo; do
    command -v "$exe" >/dev/null ||
      fail "'$exe' not found: this test needs the Debian packages slurm-wlm and munge (WITH_SLURM=1 scripts/setup.sh)"
  done
  [[ $(id -u) -eq 0 ]] || fail "this test starts slurmd, which needs root"
  CLUSTER=$WORK/slurm
  SLURM_LOCAL="$SRC/scripts/slurm-local.sh"
  trap '"$SLURM_LOCAL" stop "$CLUSTER" || true; cleanup' EXIT
  chmod 755 "$WORK"  # munged requires every folder above its socket to be searchable by all users
  eval "$("$SLURM_LOCAL" start "$CLUSTER")"
}

# slurm_jobs LOG OUT: every job Snakemake's LOG says it submitted completed (the cluster's job
# record, a line of jobcomp.txt) under its rule's name, and that job's log in OUT holds that
# rule's run. Sets SUBMITTED (the job ids) and JOBS_OF_RULE (rule -> count).
slurm_jobs() {
  local log=$1 out=$2 id record rule
  mapfile -t SUBMITTED < <(sed -nE 's/^Job [0-9]+ has been submitted with SLURM jobid ([0-9]+) .*/\1/p' "$log")
  declare -gA JOBS_OF_RULE=()
  for id in "${SUBMITTED[@]}"; do
    record=$(grep -E "^JobId=$id " "$CLUSTER/log/jobcomp.txt") || fail "Slurm has no record of job $id"
    [[ $record == *" JobState=COMPLETED "* ]] || fail "Slurm job $id did not complete: $record"
    rule=$(sed -nE 's/.* Name=snakejob_([a-z_]+)_[0-9]+ .*/\1/p' <<<"$record")
    grep -q "^rule $rule:" "$out/.snakemake/slurm_logs/rule_$rule/$id.log" || fail "the log of Slurm job $id lacks its rule $rule"
    JOBS_OF_RULE[$rule]=$((${JOBS_OF_RULE[$rule]:-0} + 1))
  done
}

# slurm_ran_locally LOG RULE...: Snakemake ran each RULE where it runs, not as a Slurm job.
slurm_ran_locally() {
  local log=$1 rule
  shift
  for rule in "$@"; do
    grep -qE "^local(rule|checkpoint) $rule:" "$log" || fail "rule $rule did not run locally"
  done
}

# slurm_stop_cancels PID LOG: once the workflow PID (in the background, logging to LOG) has
# submitted a job, SIGTERM to it must cancel every job then queued: each ends CANCELLED in the
# cluster's job record, and none is left in the queue. Sets CANCELLED (the job ids).
slurm_stop_cancels() {
  local pid=$1 log=$2 id record left
  wait_for_line "$log" "has been submitted with SLURM jobid" --pid "$pid"
  mapfile -t CANCELLED < <(squeue -h -o %i)
  ((${#CANCELLED[@]})) || fail "no job in the queue after Snakemake submitted one"
  kill -TERM "$pid"
  if wait "$pid"; then fail "the stopped workflow exited 0"; fi
  for id in "${CANCELLED[@]}"; do
    wait_for_line "$CLUSTER/log/jobcomp.txt" "^JobId=$id "
    record=$(grep -E "^JobId=$id " "$CLUSTER/log/jobcomp.txt")
    [[ $record == *" JobState=CANCELLED"* ]] || fail "the stopped workflow's job $id was not cancelled: $record"
  done
  left=$(squeue -h -o "%i %j %T")
  [[ -z $left ]] || fail "the stopped workflow left Slurm jobs behind: $left"
}
