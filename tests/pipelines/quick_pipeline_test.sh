#!/usr/bin/env bash
# The README's third command runs end to end (simulate -> mrsim + average -> compare) and leaves
# its table with mr_type as reference, the maps, the recording and the figures.
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
BUILD_DIR="$BUILD" bash "$SRC/pipelines/quick.sh" "$SRC/scenes/quick_mr.toml" "$WORK/q" >"$WORK/out.txt" 2>"$WORK/err.txt" ||
  fail "quick.sh failed: $(tail -3 "$WORK/err.txt")"
cat "$WORK/out.txt"
grep -q "from $WORK/q/mr.h5:mr_type" "$WORK/out.txt" || fail "the table is not against mr_type"
for f in mr.h5 average.h5 snapshots.h5 table.csv figures/maps.png figures/profiles.png; do
  [[ -s "$WORK/q/$f" ]] || fail "missing $f"
done
$PY - "$WORK/q/table.csv" <<'PYEOF'
import csv, sys
rows = {r["method"]: float(r["squared_difference_m2_s2"]) for r in csv.DictReader(open(sys.argv[1]))}
# The paper's ordering (Table 5): particle-based maps agree with MR far better than frame 2.
assert rows["particle_volume_gaussian"] < 1e-4, rows
assert rows["frame2"] > 10 * rows["particle_volume_gaussian"], rows
print("ok:", rows)
PYEOF
echo "PASS quick_pipeline"
