#!/usr/bin/env bash
# One member of a study (docs/study.md): pipelines/member.sh on the member's own packed bed,
# acquiring its block of the study's phase-encode schedule (study.members, study.member) and
# ending with its last excitation. Checkpoints every CHECKPOINT_S simulated seconds (default 0.5)
# let a member that was stopped (Ctrl-C, a cluster's time limit, a kill) resume where it was when
# the study is run again.
#
#   run-member.sh BIN DIR MEMBERS MEMBER THREADS --scene S [--preset P] [--set k=v ...]
# Reads DIR/bed.h5; writes DIR/mr.h5, DIR/average.h5 and DIR/timing.txt (the wall time of all the
# invocations that worked on the member, simulated time), each only when complete; with RECORD=1
# also the recording (DIR/recording.h5, or for a resumed member the pieces pipelines/member.sh
# names) and DIR/diagnostics.csv, the whole run's /diagnostics joined from them
# (pipelines/study/member_diagnostics.py); with VARIANTS=FILE also the analyses of the member's stream that FILE
# names (pipelines/member.sh), in DIR/variants/NAME/. Every invocation, stopped or not, appends
# its wall time and exit status to DIR/invocations.txt.
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
bin=${1:?usage: run-member.sh BIN DIR MEMBERS MEMBER THREADS --scene S ...}
dir=${2:?} members=${3:?} member=${4:?} threads=${5:?}
shift 5
[[ ${1:-} == --scene && -n ${2:-} ]] || { echo "run-member.sh: expected --scene SCENE after THREADS" >&2; exit 2; }
scene=$2
shift 2

start=$(date +%s.%N)
record_invocation() {
  local rc=$?
  awk -v a="$start" -v b="$(date +%s.%N)" -v rc="$rc" 'BEGIN { printf "wall_s=%.1f status=%d\n", b - a, rc }' \
    >>"$dir/invocations.txt"
}
trap record_invocation EXIT
trap 'exit 143' TERM
trap 'exit 130' INT
BIN=$bin THREADS=$threads CHECKPOINT_S=${CHECKPOINT_S:-0.5} "$here/pipelines/member.sh" "$scene" "$dir" "$@" \
  --set "study.members=$members" --set "study.member=$member" --set "particles.from_file=$dir/bed.h5" \
  --set run.stop_after_mr=true
end=$(date +%s.%N)
earlier=$(awk -F'[= ]' '{ s += $2 } END { printf "%.1f", s }' "$dir/invocations.txt" 2>/dev/null || echo 0)
invocations=$(( $(wc -l <"$dir/invocations.txt" 2>/dev/null || echo 0) + 1 ))
cat "$dir/simulate.out"
simulated=$(sed -nE 's/.* steps to t = ([0-9.eE+-]+) s in .*/\1/p' "$dir/simulate.out")
[[ -n $simulated ]] || { echo "run-member.sh: $dir/simulate.out lacks the summary line" >&2; exit 3; }
wall=$(awk -v a="$start" -v b="$end" -v e="$earlier" 'BEGIN { printf "%.1f", b - a + e }')
if [[ ${RECORD:-0} == 1 ]]; then
  "${PYTHON:-/usr/bin/python3}" "$here/pipelines/study/member_diagnostics.py" "$dir" --out "$dir/diagnostics.csv"
fi
printf 'member=%s\nmembers=%s\nwall_s=%s\ninvocations=%s\nsimulated_s=%s\n' "$member" "$members" "$wall" "$invocations" \
  "$simulated" >"$dir/timing.txt.partial"
mv "$dir/timing.txt.partial" "$dir/timing.txt"
