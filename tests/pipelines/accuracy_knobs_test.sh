#!/usr/bin/env bash
# Every knob of pipelines/accuracy/knobs.toml runs through pipelines/accuracy-cost.sh on the tiny
# coupled bed (minutes: label long): each has its CSV row with every metric finite, and each moves
# at least one of the six maps away from the reference (a knob whose keys no stage reads would
# leave all six bit-identical, since every run is deterministic and starts from the same bed).
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
export BUILD_DIR="$BUILD"
"$SRC/pipelines/accuracy-cost.sh" --scene "$SRC/tests/pipelines/scenes/coupled_tiny.toml" \
  --preset "$SRC/tests/pipelines/scenes/accuracy_tiny_preset.toml" --cores 2 --out "$WORK/acc" \
  >"$WORK/acc.log" 2>&1 || { tail -40 "$WORK/acc.log"; fail "accuracy-cost.sh failed"; }
$PY - "$WORK/acc/accuracy.csv" "$SRC/pipelines/accuracy/knobs.toml" <<'PYEOF'
import csv, math, sys, tomllib
rows = {(r["run"], r["bed"]): r for r in csv.DictReader(open(sys.argv[1]))}
knobs = tomllib.load(open(sys.argv[2], "rb"))
maps = ["mr_type", "frame1", "frame2", "particle_tophat", "particle_gaussian", "particle_volume_gaussian"]
for name in knobs:
    r = rows.get((name, "bed0"))
    assert r is not None, f"{name}: no row"
    values = {k: float(v) for k, v in r.items() if k not in ("run", "bed")}
    bad = [k for k, v in values.items() if not math.isfinite(v)]
    assert not bad, f"{name}: not finite: {bad}"
    assert any(values[f"d2_{m}_m2_s2"] > 0 for m in maps), f"{name}: moved no map"
print("every knob ran:", len(knobs))
PYEOF
echo "PASS accuracy_knobs"
