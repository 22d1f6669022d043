# Sourced by paper-study.sh and accuracy-cost.sh, after they define here= (the repository) and
# die() (one error line, exit 2).
#
# resolve_preset NAME|FILE: the preset file (scenes/presets/NAME.toml or FILE), or die.
resolve_preset() {
  if [[ -f $1 ]]; then realpath "$1"; return; fi
  [[ -f $here/scenes/presets/$1.toml ]] ||
    die "--preset $1: neither a file nor one of: $(ls "$here/scenes/presets" | sed 's/\.toml$//' | tr '\n' ' ')"
  echo "$here/scenes/presets/$1.toml"
}

# stage_bin: the stages' folder (BUILD_DIR/bin, default build/bin, absolute), or die if a stage or
# Snakemake is missing.
stage_bin() {
  local bin exe
  bin=$(realpath -m "${BUILD_DIR:-$here/build}")/bin
  for exe in simulate mrsim average compare; do
    [[ -x $bin/$exe ]] || die "$bin/$exe not found: run scripts/setup.sh first"
  done
  command -v snakemake >/dev/null || die "snakemake not found: run scripts/setup.sh first"
  echo "$bin"
}

# cancel_slurm_jobs: scancel every job of this user whose working directory is FBMR_SLURM_WORKDIR.
cancel_slurm_jobs() {
  local ids
  ids=$(squeue -h -u "$(id -un)" -o "%i %Z" 2>/dev/null | awk -v d="$FBMR_SLURM_WORKDIR" '$2 == d { print $1 }')
  [[ -z $ids ]] && return 0
  echo "run-snakemake: cancelling Slurm jobs $(echo $ids) of $FBMR_SLURM_WORKDIR" >&2
  scancel $ids || true
}

# run_snakemake ARGS... runs Snakemake in a
# process group of its own and, on SIGINT or SIGTERM (Ctrl-C, a cluster's time limit, kill),
# stops that whole group, Snakemake and the stages of its running jobs together, so that nothing
# outlives the command. Snakemake then removes the running jobs' incomplete outputs, and the same
# command later redoes only what is missing. Returns Snakemake's exit status (non-zero if stopped).
# With FBMR_SLURM_WORKDIR=DIR (a --slurm study in DIR: its jobs are not in the group) Snakemake
# alone gets SIGTERM (it submits no more) and the Slurm jobs working in DIR are cancelled
# (scancel). Snakemake's own cancelling runs on SIGINT, which a background process of a
# non-interactive shell ignores, so it cannot be relied on here.
run_snakemake() {
  setsid snakemake "$@" &
  # A stopped study exits 130 (SIGINT) or 143 (SIGTERM) whatever Snakemake's own status.
  local child=$! rc=0 stop stopped=0
  if [[ -n ${FBMR_SLURM_WORKDIR:-} ]]; then stop='kill -TERM "'"$child"'"; cancel_slurm_jobs'
  else stop='kill -TERM -- "-'"$child"'"'
  fi
  trap 'stopped=130; '"$stop"' 2>/dev/null || true' INT
  trap 'stopped=143; '"$stop"' 2>/dev/null || true' TERM
  while :; do
    rc=0
    wait "$child" || rc=$?
    kill -0 "$child" 2>/dev/null || break
  done
  trap - INT TERM
  # Snakemake may exit before the stages of its jobs have: wait for the whole group, for at most
  # a minute, then kill what is left.
  local waited=0
  while kill -0 -- "-$child" 2>/dev/null; do
    if ((waited >= 300)); then kill -KILL -- "-$child" 2>/dev/null || true; break; fi
    sleep 0.2
    waited=$((waited + 1))
  done
  ((stopped == 0)) || return "$stopped"
  return "$rc"
}
