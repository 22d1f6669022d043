#!/usr/bin/env bash
# Benchmark (not a test): stream throughput simulate -> 1 and 3 subscribers over ipc and tcp,
# (tcp with CURVE, as a study runs it) for the paper's 30,250-particle mr samples (726 kB of positions each), with peak memory.
# Uses a kinematic plug scene with an [mr] table cut to 8 windows of 339 samples (map.nz = 8).
#   pipelines/bench-stream.sh [PARTICLES=30250] [WINDOWS=8]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bin=${BUILD_DIR:-$here/build}/bin
particles=${1:-30250}
windows=${2:-8}
for n in "$particles" "$windows"; do
  [[ $n =~ ^[1-9][0-9]*$ ]] || { echo "bench-stream.sh: error: '$n' is not a positive integer" >&2; exit 2; }
done
work=$(mktemp -d)
pids=()
trap 'for p in "${pids[@]:-}"; do kill "$p" 2>/dev/null || true; done; rm -rf "$work"' EXIT

scene=(--scene "$here/scenes/kinematic_plug.toml" --set particles.count="$particles" --set map.nz="$windows"
       --set mr.averages=1 --set run.duration_s="$(awk -v w="$windows" 'BEGIN { print w * 0.01 + 0.01 }')"
       --set output.frames.interval_s=1)
"$bin/simulate" --make-keys "$work/keys" >/dev/null  # tcp streams are CURVE-encrypted (docs/stream.md)
for transport in ipc tcp; do
  for subs in 1 3; do
    keys=()
    if [[ $transport == ipc ]]; then ep="ipc://$work/s.ipc"; else ep="tcp://127.0.0.1:$((20000 + RANDOM % 20000))"; keys=("$work/keys"); fi
    pids=()
    for ((i = 0; i < subs; i++)); do
      /usr/bin/time -f "sink peak RSS %M kB" "$bin/stream_sink" "$ep" mr "${keys[@]}" >"$work/sink$i.out" 2>"$work/sink$i.err" &
      pids+=($!)
    done
    /usr/bin/time -f "simulate peak RSS %M kB" "$bin/simulate" "${scene[@]}" --publish "$ep" --wait "$subs" \
      ${keys:+--keys "$keys"} \
      >"$work/sim.out" 2>"$work/sim.err"
    for p in "${pids[@]}"; do wait "$p"; done
    echo "== $transport, $subs subscriber(s)"
    cat "$work/sim.out"; grep "peak RSS" "$work/sim.err"
    for ((i = 0; i < subs; i++)); do cat "$work/sink$i.out"; grep "peak RSS" "$work/sink$i.err"; done
  done
done
