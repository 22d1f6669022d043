#!/usr/bin/env bash
# Quick pipeline: simulate -> average as linked processes on a small kinematic scene, then the
# paper's Table 5-style comparison. Cleans up every process it started, on success or error.
#
#   pipelines/quick.sh [SCENE] [OUTDIR]      (defaults: scenes/kinematic_gulf_stream.toml, out/quick)
#   BUILD_DIR=build pipelines/quick.sh
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bin=${BUILD_DIR:-$here/build}/bin
scene=${1:-$here/scenes/kinematic_gulf_stream.toml}
out=${2:-$here/out/quick}
mkdir -p "$out"
for exe in simulate average compare; do
  [[ -x $bin/$exe ]] || { echo "quick.sh: $bin/$exe not found: run scripts/setup.sh first" >&2; exit 2; }
done

endpoint="ipc://$(mktemp -u "${TMPDIR:-/tmp}/fbmr-quick.XXXXXX").ipc"
pids=()
cleanup() {
  for p in "${pids[@]:-}"; do [[ -n $p ]] && kill "$p" 2>/dev/null || true; done
  rm -f "${endpoint#ipc://}"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

"$bin/average" --scene "$scene" --from "$endpoint" --out "$out/average.h5" --timeout-s 120 &
pids+=($!)
"$bin/simulate" --scene "$scene" --publish "$endpoint" --wait 1 --record "$out/snapshots.h5"
for p in "${pids[@]}"; do wait "$p"; done
pids=()

"$bin/compare" --reference "$out/average.h5:particle_volume_gaussian" "$out/average.h5" \
  --csv "$out/table.csv" --figures "$out/figures"
echo "quick.sh: maps, table and figures in $out" >&2
