#!/usr/bin/env bash
# One simulation feeds mrsim and average at once (the paper's section 3: model the experiment):
# the MR-type map and the five averaged maps, compared with mr_type as reference (Table 5 style),
# with CSV and figures. The mr windows stream through memory; nothing but maps reaches disk
# unless RECORD=1 (then the frames are recorded too, for rerunning average alone).
#
#   pipelines/mr-vs-average.sh SCENE [OUTDIR]       (SCENE must have an [mr] table)
#   BUILD_DIR=build RECORD=1 pipelines/mr-vs-average.sh scenes/quick_mr.toml out/mr
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bin=${BUILD_DIR:-$here/build}/bin
scene=${1:?usage: mr-vs-average.sh SCENE [OUTDIR]}
out=${2:-$here/out/mr-vs-average}
mkdir -p "$out"
for exe in simulate mrsim average compare; do
  [[ -x $bin/$exe ]] || { echo "mr-vs-average.sh: $bin/$exe not found: run scripts/setup.sh first" >&2; exit 2; }
done
grep -q '^\[mr\]' "$scene" || { echo "mr-vs-average.sh: $scene has no [mr] table" >&2; exit 2; }

endpoint="ipc://$(mktemp -u "${TMPDIR:-/tmp}/fbmr-mr.XXXXXX").ipc"
pids=()
cleanup() {
  for p in "${pids[@]:-}"; do [[ -n $p ]] && kill "$p" 2>/dev/null || true; done
  rm -f "${endpoint#ipc://}"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

"$bin/mrsim" --scene "$scene" --from "$endpoint" --out "$out/mr.h5" --timeout-s 300 &
pids+=($!)
"$bin/average" --scene "$scene" --from "$endpoint" --out "$out/average.h5" --timeout-s 300 &
pids+=($!)
record=()
[[ ${RECORD:-0} == 1 ]] && record=(--record "$out/snapshots.h5")
"$bin/simulate" --scene "$scene" --publish "$endpoint" --wait 2 "${record[@]}"
for p in "${pids[@]}"; do wait "$p"; done
pids=()

"$bin/compare" --reference="$out/mr.h5:mr_type" --csv="$out/table.csv" --figures="$out/figures" -- "$out/average.h5"
echo "mr-vs-average.sh: maps, table and figures in $out" >&2
