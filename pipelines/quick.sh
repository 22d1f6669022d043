#!/usr/bin/env bash
# Quick pipeline on the small default scene: simulate -> mrsim + average as linked processes,
# then the paper's Table 5-style comparison with the MR-type map as reference, CSV and figures.
#
#   pipelines/quick.sh [SCENE] [OUTDIR]      (defaults: scenes/quick_mr.toml, out/quick)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
RECORD=${RECORD:-1} exec "$here/pipelines/mr-vs-average.sh" "${1:-$here/scenes/quick_mr.toml}" "${2:-$here/out/quick}"
