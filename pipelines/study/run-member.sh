#!/usr/bin/env bash
# One member of a study (docs/study.md): its own packed bed streamed from simulate into mrsim and
# average at once over an ipc socket inside the member's folder, so members on different hosts
# share nothing but the file system they write to. The member acquires its block of the study's
# phase-encode schedule (study.members, study.member) and the run ends with its last excitation.
#
#   run-member.sh BIN DIR MEMBERS MEMBER THREADS --scene S [--preset P] [--set k=v ...]
# Reads DIR/bed.h5; writes DIR/mr.h5, DIR/average.h5 and DIR/timing.txt (wall and simulated
# time), each only when complete; with RECORD=1 also the frames, DIR/recording.h5.
set -euo pipefail
bin=${1:?usage: run-member.sh BIN DIR MEMBERS MEMBER THREADS SCENE-ARGS...}
dir=${2:?} members=${3:?} member=${4:?} threads=${5:?}
shift 5
scene_args=("$@")
study=(--set "study.members=$members" --set "study.member=$member")
endpoint="ipc://$(cd "$dir" && pwd)/stream.ipc"

pids=()
cleanup() {
  local p
  for p in "${pids[@]:-}"; do [[ -n $p ]] && kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -f "${endpoint#ipc://}"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

start=$(date +%s.%N)
"$bin/mrsim" "${scene_args[@]}" "${study[@]}" --from "$endpoint" --out "$dir/mr.h5" --timeout-s 600 &
pids+=($!)
"$bin/average" "${scene_args[@]}" "${study[@]}" --from "$endpoint" --out "$dir/average.h5" --timeout-s 600 &
pids+=($!)
record=()
[[ ${RECORD:-0} == 1 ]] && record=(--record "$dir/recording.h5")
"$bin/simulate" "${scene_args[@]}" "${study[@]}" --set "particles.from_file=$dir/bed.h5" "${record[@]}" \
  --set run.stop_after_mr=true --threads "$threads" --publish "$endpoint" --wait 2 | tee "$dir/simulate.out"
for p in "${pids[@]}"; do wait "$p"; done
pids=()
end=$(date +%s.%N)
simulated=$(sed -nE 's/.* steps to t = ([0-9.eE+-]+) s in .*/\1/p' "$dir/simulate.out")
[[ -n $simulated ]] || { echo "run-member.sh: $dir/simulate.out lacks the summary line" >&2; exit 3; }
wall=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.1f", b - a }')
printf 'member=%s\nmembers=%s\nwall_s=%s\nsimulated_s=%s\n' "$member" "$members" "$wall" "$simulated" >"$dir/timing.txt.partial"
mv "$dir/timing.txt.partial" "$dir/timing.txt"
