#!/usr/bin/env bash
# One member of a study: simulate -> mrsim + average over one ipc stream, every stage saving its
# state at the stream's checkpoint messages (README, "Stop and resume a member"). Stopped at any
# point (SIGTERM, a wall-time limit, SIGKILL, a reboot), the same command resumes all three from
# the newest checkpoint they all hold; the results equal an uninterrupted run's bit for bit.
#
#   pipelines/member.sh SCENE OUTDIR [--set table.key=value ...]   -> OUTDIR/mr.h5, OUTDIR/average.h5
#   CHECKPOINT_S=0.5 pipelines/member.sh scenes/quick_mr.toml out/m0   (simulated s between checkpoints)
# Any stage option may follow OUTDIR (--set, --preset). THREADS=N gives simulate N threads;
# RECORD=1 also records the frames to OUTDIR/recording.h5; a resumed member records what follows its
# checkpoint n to OUTDIR/recording.from-checkpoint-n.h5 (marked as a continuation, docs/formats.md)
# and keeps the stopped run's recording (recording.partial.h5, or recording.h5.partial after a
# kill): together they hold every frame. simulate's summary goes to
# OUTDIR/simulate.out. Needs python3 with h5py to read the checkpoints' numbers (PYTHON, default
# /usr/bin/python3).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bin=${BIN:-${BUILD_DIR:-$here/build}/bin}
scene=${1:?usage: member.sh SCENE OUTDIR [--set table.key=value ...]}
out=${2:?usage: member.sh SCENE OUTDIR [--set table.key=value ...]}
shift 2
args=(--scene "$scene" "$@")
every=${CHECKPOINT_S:-1}
mkdir -p "$out"
if [[ -e $out/mr.h5 && -e $out/average.h5 ]]; then
  echo "member.sh: $out already holds mr.h5 and average.h5" >&2
  exit 0
fi

files=("$out/simulate_checkpoint.h5" "$out/mrsim_state.h5" "$out/average_state.h5")
rs=() rm=() ra=()
record=()
[[ ${RECORD:-0} == 1 ]] && record=(--record "$out/recording.h5")
threads=()
[[ -n ${THREADS:-} ]] && threads=(--threads "$THREADS")
if [[ -e ${files[0]} && -e ${files[1]} && -e ${files[2]} ]]; then
  # A subscriber may be one checkpoint behind simulate (which writes before it sends): resume at
  # the newest checkpoint all three hold; each stage then takes FILE.h5 or FILE.previous.h5.
  n=$("${PYTHON:-/usr/bin/python3}" -c 'import sys, h5py; print(min(int(h5py.File(f, "r")["stream"].attrs["checkpoints"]) for f in sys.argv[1:]))' "${files[@]}")
  rs=(--restart "${files[0]}" --restart-checkpoint "$n")
  rm=(--restart "${files[1]}" --restart-checkpoint "$n")
  ra=(--restart "${files[2]}" --restart-checkpoint "$n")
  [[ ${RECORD:-0} == 1 ]] && record=(--record "$out/recording.from-checkpoint-$n.h5")
  echo "member.sh: resuming $out from checkpoint $n" >&2
fi

endpoint="ipc://$(mktemp -u "${TMPDIR:-/tmp}/fbmr-member.XXXXXX").ipc"
pids=()
cleanup() {  # stops the stages and waits for them: none may still write a state when this exits
  for p in "${pids[@]:-}"; do [[ -n $p ]] && kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -f "${endpoint#ipc://}"
}
trap cleanup EXIT
trap 'exit 143' TERM
trap 'exit 130' INT

# The subscribers wait as long as simulate runs: the start-up discard sends them nothing, and on a
# busy machine it lasts longer than any fixed silence limit. Instead the stages end together: the
# first that fails ends the member, and the EXIT trap stops the others.
silence=(--timeout-s "${SILENCE_S:-604800}")
"$bin/mrsim" "${args[@]}" --from "$endpoint" --out "$out/mr.h5" --checkpoint "${files[1]}" "${rm[@]}" "${silence[@]}" &
pids+=($!)
"$bin/average" "${args[@]}" --from "$endpoint" --out "$out/average.h5" --checkpoint "${files[2]}" "${ra[@]}" \
  "${silence[@]}" &
pids+=($!)
"$bin/simulate" "${args[@]}" --publish "$endpoint" --wait 2 --checkpoint "${files[0]}" --checkpoint-interval-s "$every" \
  "${rs[@]}" "${record[@]}" "${threads[@]}" >"$out/simulate.out" &
pids+=($!)
for _ in "${pids[@]}"; do wait -n; done  # set -e: a stage's failure ends the member here
pids=()
echo "member.sh: $out/mr.h5 and $out/average.h5 written" >&2
