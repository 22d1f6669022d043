#!/usr/bin/env bash
# compare on two plug flows of different speed gives exactly the squared speed difference
# (0.3 - 0.1)^2 = 0.04 m^2/s^2 for every particle-based and frame-1 map; figures are written, and
# the Table 5 bar chart draws the table's values (its bar heights, kept in the PNG, = the CSV's).
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
SCENE="$SRC/scenes/kinematic_plug.toml"
for v in 0.1 0.3; do
  "$BIN/simulate" --scene "$SCENE" --set motion.velocity_m_s=$v --set run.duration_s=0.5 --record "$WORK/p$v.h5" >/dev/null
  "$BIN/average" --scene "$SCENE" --from "$WORK/p$v.h5" --out "$WORK/m$v.h5" >/dev/null
done
"$BIN/compare" --reference "$WORK/m0.1.h5:particle_volume_gaussian" "$WORK/m0.3.h5" --csv "$WORK/t.csv" \
  --figures "$WORK/fig" | tee "$WORK/table.txt"
$PY - "$WORK/t.csv" <<'PYEOF'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 5, f"expected 5 rows, got {len(rows)}"
for r in rows:
    d = float(r["squared_difference_m2_s2"])
    if r["method"] == "frame2":
        assert 0.0 < d, r
        continue
    assert abs(d - 0.04) <= 1e-14, f"{r['method']}: expected 0.04, got {d!r}, tolerance 1e-14"
    assert int(r["pixels"]) > 1000, r
print("ok: squared differences", {r["method"]: r["squared_difference_m2_s2"] for r in rows})
PYEOF
for f in maps difference profiles table5; do [[ -s "$WORK/fig/$f.png" ]] || fail "missing figure $f.png"; done
$PY - "$WORK/t.csv" "$WORK/fig/table5.png" <<'PYEOF'
import csv, sys
from PIL import Image
table = [float(r["squared_difference_m2_s2"]) for r in csv.DictReader(open(sys.argv[1]))]
drawn = [float(v) for v in Image.open(sys.argv[2]).text["fluidbed-mr squared_difference_m2_s2"].split(",")]
assert drawn == table, f"table5.png draws {drawn}, the table holds {table}"
print("ok: table5.png draws the table's values", drawn)
PYEOF
echo "PASS compare_plug"
