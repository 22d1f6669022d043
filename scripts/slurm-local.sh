#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for trying or testing the study's `--slurm` mode
# (docs/study.md, "Clusters"): munged, slurmctld and slurmd started by hand (no systemd needed),
# with every file they use (config, munge key and socket, state, spool, logs, pid files) under
# one folder, so nothing outside it is touched. Needs root and the Debian packages slurm-wlm and
# munge (`WITH_SLURM=1 scripts/setup.sh`).
#
#   scripts/slurm-local.sh start  [DIR]   start what is not running; prints `export SLURM_CONF=...`
#   scripts/slurm-local.sh status [DIR]   exit 0 when all three daemons run and the node is idle/up
#   scripts/slurm-local.sh stop   [DIR]   cancel the cluster's jobs, stop its daemons
# DIR defaults to ${TMPDIR:-/tmp}/fbmr-slurm. All three commands are idempotent. Use it with
#   eval "$(scripts/slurm-local.sh start)"; pipelines/paper-study.sh ... --slurm
# The node has the machine's real CPUs and memory (`slurmd -C`) and one partition, `local`.
# Accounting is off (no slurmdbd): `sacct` answers "accounting storage is disabled", and
# finished jobs are recorded in DIR/log/jobcomp.txt instead (one line per job, with its state).
set -euo pipefail
die() { echo "slurm-local.sh: $*" >&2; exit 2; }

cmd=${1:-}
[[ $cmd == start || $cmd == stop || $cmd == status ]] || die "usage: slurm-local.sh start|stop|status [DIR]"
dir=$(realpath -m "${2:-${TMPDIR:-/tmp}/fbmr-slurm}")
conf=$dir/slurm.conf
socket=$dir/munge/munge.socket
export SLURM_CONF=$conf
# How long a daemon may take to come up or go down (polled, not slept).
timeout_s=60

for exe in munged mungekey slurmctld slurmd sinfo scontrol scancel squeue; do
  command -v "$exe" >/dev/null || die "'$exe' not found: install the Debian packages slurm-wlm and munge (WITH_SLURM=1 scripts/setup.sh)"
done

# pid_of NAME: the pid in NAME's pid file if that process is alive and is NAME, else nothing.
pid_file() { case $1 in munged) echo "$dir/munge/munged.pid" ;; *) echo "$dir/$1.pid" ;; esac; }
pid_of() {
  local f pid
  f=$(pid_file "$1")
  [[ -s $f ]] || return 0
  pid=$(<"$f")
  [[ $pid =~ ^[0-9]+$ && $(cat "/proc/$pid/comm" 2>/dev/null) == "$1" ]] && echo "$pid"
  return 0
}

# poll WHAT CONDITION...: runs CONDITION every 0.2 s until it succeeds or timeout_s passes.
poll() {
  local what=$1 i
  shift
  for ((i = 0; i < timeout_s * 5; i++)); do
    "$@" && return 0
    sleep 0.2
  done
  echo "slurm-local.sh: timed out after ${timeout_s} s waiting for $what" >&2
  return 1
}
none_running() { [[ -z $(pid_of munged)$(pid_of slurmctld)$(pid_of slurmd) ]]; }
node_up() { [[ $(sinfo -h -o %T 2>/dev/null) =~ ^(idle|mixed|allocated) ]]; }
no_jobs() { [[ -z $(squeue -h -o %i 2>/dev/null) ]]; }
gone() { [[ -z $(pid_of "$1") ]]; }
running() { [[ -n $(pid_of "$1") ]]; }

free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

write_conf() {
  local node_line node ctld_port slurmd_port
  # The machine's real CPUs, sockets, cores and memory, as slurmd itself detects them.
  node_line=$(slurmd -C | head -n1)
  node=$(sed -E 's/^NodeName=([^ ]+).*/\1/' <<<"$node_line")
  ctld_port=$(free_port)
  slurmd_port=$(free_port)
  [[ $ctld_port != "$slurmd_port" ]] || slurmd_port=$(free_port)
  cat >"$conf.partial" <<EOF
# Written by scripts/slurm-local.sh: a one-node cluster whose files all live in $dir.
ClusterName=fbmr-local
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
# No cgroups (a VM or container may not delegate them): processes are tracked by parentage.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/affinity
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$dir/log/jobcomp.txt
MailProg=/bin/true
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
DefMemPerCPU=1024
ReturnToService=2
$node_line NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=local Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
  mv "$conf.partial" "$conf"
}

start_munged() {
  [[ -n $(pid_of munged) ]] && return 0
  # munged requires its socket's folder to be searchable by everyone and its key private.
  mkdir -p "$dir/munge"
  chmod 755 "$dir/munge"
  [[ -s $dir/munge/munge.key ]] || mungekey --create --keyfile="$dir/munge/munge.key"
  chmod 600 "$dir/munge/munge.key"
  munged --key-file="$dir/munge/munge.key" --socket="$socket" --pid-file="$(pid_file munged)" \
    --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/munged.seed" ||
    { tail -n 5 "$dir/munge/munged.log" >&2; die "munged did not start (log: $dir/munge/munged.log)"; }
  poll "munged's socket $socket" test -S "$socket"
}

start_daemon() {
  local name=$1
  shift
  [[ -n $(pid_of "$name") ]] && return 0
  "$name" -f "$conf" "$@" || { tail -n 5 "$dir/log/$name.log" >&2; die "$name did not start (log: $dir/log/$name.log)"; }
  poll "$name's pid file" running "$name" || die "$name did not start (log: $dir/log/$name.log)"
}

start() {
  [[ $(id -u) -eq 0 ]] || die "start needs root: slurmd runs each job as the user who submitted it"
  mkdir -p "$dir/state" "$dir/spool" "$dir/log"
  chmod 755 "$dir"
  if none_running || [[ ! -s $conf ]]; then write_conf; fi
  start_munged
  start_daemon slurmctld
  start_daemon slurmd -N "$(sed -nE 's/^PartitionName=local Nodes=([^ ]+).*/\1/p' "$conf")"
  poll "the node to come up (sinfo; logs in $dir/log)" node_up || { sinfo >&2 || true; exit 1; }
  echo "slurm-local.sh: one-node cluster up in $dir: $(sinfo -h -o '%P %D node(s) %c CPUs %m MB %T')" >&2
  echo "export SLURM_CONF=$conf"
}

stop_daemon() {
  local name=$1 pid
  pid=$(pid_of "$name")
  [[ -n $pid ]] || return 0
  poll "$name to stop" gone "$name" && return 0
  echo "slurm-local.sh: sending SIGTERM to $name ($pid)" >&2
  kill -TERM "$pid" 2>/dev/null || true
  poll "$name to stop after SIGTERM" gone "$name" || { kill -KILL "$pid" 2>/dev/null || true; }
}

stop() {
  if [[ -n $(pid_of slurmctld) ]]; then
    # Every job on this private cluster belongs to it: cancel them so no job step outlives it.
    scancel --partition=local 2>/dev/null || true
    poll "the cluster's jobs to end" no_jobs || true
    scontrol shutdown >/dev/null 2>&1 || true
  fi
  stop_daemon slurmd
  stop_daemon slurmctld
  if [[ -n $(pid_of munged) ]]; then munged --stop --socket="$socket" >/dev/null 2>&1 || true; fi
  stop_daemon munged
  echo "slurm-local.sh: stopped (files kept in $dir)" >&2
}

status() {
  local name pid all=0
  for name in munged slurmctld slurmd; do
    pid=$(pid_of "$name")
    if [[ -n $pid ]]; then echo "$name: running (pid $pid)"; else echo "$name: not running"; all=1; fi
  done
  if [[ -n $(pid_of slurmctld) ]]; then
    sinfo || all=1
    node_up || all=1
  fi
  ((all == 0)) && echo "export SLURM_CONF=$conf"
  return "$all"
}

"$cmd"
