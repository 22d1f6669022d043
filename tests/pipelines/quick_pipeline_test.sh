#!/usr/bin/env bash
# The README's third command runs end to end and leaves its table, maps and figures.
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
BUILD_DIR="$BUILD" bash "$SRC/pipelines/quick.sh" "$SRC/scenes/kinematic_gulf_stream.toml" "$WORK/q" | tee "$WORK/out.txt"
grep -q "particle_volume_gaussian" "$WORK/out.txt" || fail "no table printed"
for f in average.h5 snapshots.h5 table.csv figures/maps.png; do [[ -s "$WORK/q/$f" ]] || fail "missing $f"; done
echo "PASS quick_pipeline"
