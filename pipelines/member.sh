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
#
# VARIANTS=FILE adds analyses of the same stream (docs/stream.md, "Analyses that share a stream"):
# each line `NAME table.key=value ...` is one more mrsim + average pair with those overrides after
# the member's own, writing OUTDIR/variants/NAME/mr.h5 and average.h5 (and its states there). A
# variant may only change what simulate never reads: member.sh asks simulate
# (--list-read-keys, saved as OUTDIR/simulate_reads.txt) and refuses, exit 2, a variant that sets a
# key simulate reads. The variants checkpoint, stop and resume with the member; a variant that
# fails ends the member like any stage.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bin=${BIN:-${BUILD_DIR:-$here/build}/bin}
scene=${1:?usage: member.sh SCENE OUTDIR [--set table.key=value ...]}
out=${2:?usage: member.sh SCENE OUTDIR [--set table.key=value ...]}
shift 2
args=(--scene "$scene" "$@")
every=${CHECKPOINT_S:-1}
py=${PYTHON:-/usr/bin/python3}
mkdir -p "$out"

# The variants: names, and each one's assignments as one line (an assignment holds no spaces).
names=() variant_sets=()
if [[ -n ${VARIANTS:-} ]]; then
  [[ -f $VARIANTS ]] || { echo "member.sh: VARIANTS=$VARIANTS: no such file" >&2; exit 2; }
  while read -r name assignments; do
    [[ -z $name || $name == \#* ]] && continue
    [[ $name =~ ^[A-Za-z0-9_.-]+$ && $name != . && $name != .. ]] \
      || { echo "member.sh: $VARIANTS: variant name '$name': letters, digits, '_', '.', '-' only" >&2; exit 2; }
    for seen in "${names[@]}"; do
      [[ $seen != "$name" ]] || { echo "member.sh: $VARIANTS: variant '$name' is named twice" >&2; exit 2; }
    done
    names+=("$name")
    variant_sets+=("$assignments")
  done <"$VARIANTS"
fi
assignments_of() {  # the assignments of variant $1 (its index), NUL-separated
  local -a words
  read -r -a words <<<"${variant_sets[$1]}"
  ((${#words[@]} == 0)) || printf '%s\0' "${words[@]}"
}

missing_variants=()
for name in "${names[@]}"; do
  [[ -e $out/variants/$name/mr.h5 && -e $out/variants/$name/average.h5 ]] || missing_variants+=("$name")
done
if [[ -e $out/mr.h5 && -e $out/average.h5 ]]; then
  if ((${#missing_variants[@]} == 0)); then
    echo "member.sh: $out already holds mr.h5 and average.h5 (and those of its ${#names[@]} variants)" >&2
    exit 0
  fi
  echo "member.sh: $out holds mr.h5 and average.h5 but ran without the variants ${missing_variants[*]}; move" \
    "its outputs away to rerun it with them" >&2
  exit 2
fi

files=("$out/simulate_checkpoint.h5" "$out/mrsim_state.h5" "$out/average_state.h5")
if ((${#names[@]})); then
  # Each variant must leave simulate's stream as it is: simulate, set up as it will run, says
  # what it reads of the scene.
  "$bin/simulate" "${args[@]}" --list-read-keys >"$out/simulate_reads.txt.partial" \
    2>"$out/simulate_reads.log" || { rc=$?; cat "$out/simulate_reads.log" >&2; exit "$rc"; }
  mv "$out/simulate_reads.txt.partial" "$out/simulate_reads.txt"
  for i in "${!names[@]}"; do
    mapfile -d '' -t assignments < <(assignments_of "$i")
    if ! why=$("$py" "$here/pipelines/shares_stream.py" "$out/simulate_reads.txt" "${assignments[@]}"); then
      echo "member.sh: variant '${names[$i]}' cannot share the stream: ${why:-see above}" >&2
      exit 2
    fi
    mkdir -p "$out/variants/${names[$i]}"
    files+=("$out/variants/${names[$i]}/mrsim_state.h5" "$out/variants/${names[$i]}/average_state.h5")
  done
fi
rs=() rm=() ra=()
record=()
[[ ${RECORD:-0} == 1 ]] && record=(--record "$out/recording.h5")
threads=()
[[ -n ${THREADS:-} ]] && threads=(--threads "$THREADS")
all_states=1
for f in "${files[@]}"; do [[ -e $f ]] || all_states=0; done
n=""
if ((all_states)); then
  # A subscriber may be one checkpoint behind simulate (which writes before it sends): resume at
  # the newest checkpoint all stages hold; each stage then takes FILE.h5 or FILE.previous.h5.
  n=$("$py" -c 'import sys, h5py; print(min(int(h5py.File(f, "r")["stream"].attrs["checkpoints"]) for f in sys.argv[1:]))' "${files[@]}")
  rs=(--restart "${files[0]}" --restart-checkpoint "$n")
  rm=(--restart "${files[1]}" --restart-checkpoint "$n")
  ra=(--restart "${files[2]}" --restart-checkpoint "$n")
  [[ ${RECORD:-0} == 1 ]] && record=(--record "$out/recording.from-checkpoint-$n.h5")
  echo "member.sh: resuming $out from checkpoint $n" >&2
fi
restart_of() { [[ -n $n ]] && printf '%s\0' --restart "$1" --restart-checkpoint "$n"; }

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
for i in "${!names[@]}"; do
  d=$out/variants/${names[$i]}
  mapfile -d '' -t assignments < <(assignments_of "$i")
  sets=()
  for a in "${assignments[@]}"; do sets+=(--set "$a"); done
  mapfile -d '' -t vrm < <(restart_of "$d/mrsim_state.h5")
  mapfile -d '' -t vra < <(restart_of "$d/average_state.h5")
  "$bin/mrsim" "${args[@]}" "${sets[@]}" --from "$endpoint" --out "$d/mr.h5" --checkpoint "$d/mrsim_state.h5" \
    "${vrm[@]}" "${silence[@]}" &
  pids+=($!)
  "$bin/average" "${args[@]}" "${sets[@]}" --from "$endpoint" --out "$d/average.h5" --checkpoint "$d/average_state.h5" \
    "${vra[@]}" "${silence[@]}" &
  pids+=($!)
done
"$bin/simulate" "${args[@]}" --publish "$endpoint" --wait "$((2 + 2 * ${#names[@]}))" --checkpoint "${files[0]}" --checkpoint-interval-s "$every" \
  "${rs[@]}" "${record[@]}" "${threads[@]}" >"$out/simulate.out" &
pids+=($!)
for _ in "${pids[@]}"; do wait -n; done  # set -e: a stage's failure ends the member here
pids=()
echo "member.sh: $out/mr.h5 and $out/average.h5 written (and those of its ${#names[@]} variants)" >&2
