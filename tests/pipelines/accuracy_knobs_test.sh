#!/usr/bin/env bash
# Every knob of pipelines/accuracy/knobs.toml runs through pipelines/accuracy-cost.sh on the tiny
# coupled bed (minutes: label long): each has its CSV row with every metric finite, and each moves
# at least one of the six maps away from the reference (a knob whose keys no stage reads would
# leave all six bit-identical, since every run is deterministic and starts from the same bed). A
# knob that only restates the reference's own settings (gas2_refresh80 is the tiny preset's
# coupling) must give exactly zero in every map: the reference against itself.
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
export BUILD_DIR="$BUILD"
"$SRC/pipelines/accuracy-cost.sh" --scene "$SRC/tests/pipelines/scenes/coupled_tiny.toml" \
  --preset "$SRC/tests/pipelines/scenes/accuracy_tiny_preset.toml" --cores 2 --out "$WORK/acc" \
  >"$WORK/acc.log" 2>&1 || { tail -40 "$WORK/acc.log"; fail "accuracy-cost.sh failed"; }
$PY - "$WORK/acc/accuracy.csv" "$SRC/pipelines/accuracy/knobs.toml" \
  "$SRC/tests/pipelines/scenes/accuracy_tiny_preset.toml" <<'PYEOF'
import csv, math, sys, tomllib
rows = {(r["run"], r["bed"]): r for r in csv.DictReader(open(sys.argv[1]))}
knobs = tomllib.load(open(sys.argv[2], "rb"))
preset = {f"{table}.{key}": value for table, keys in tomllib.load(open(sys.argv[3], "rb")).items()
          for key, value in keys.items()}
restated = 0
maps = ["mr_type", "frame1", "frame2", "particle_tophat", "particle_gaussian", "particle_volume_gaussian"]
for name in knobs:
    r = rows.get((name, "bed0"))
    assert r is not None, f"{name}: no row"
    values = {k: float(v) for k, v in r.items() if k not in ("run", "bed", "shares_simulation_of")}
    bad = [k for k, v in values.items() if not math.isfinite(v)]
    assert not bad, f"{name}: not finite: {bad}"
    if all(key in preset and preset[key] == value for key, value in knobs[name].items()):
        assert all(values[f"d2_{m}_m2_s2"] == 0 for m in maps), f"{name} restates the reference but moved a map"
        restated += 1
        continue
    assert any(values[f"d2_{m}_m2_s2"] > 0 for m in maps), f"{name}: moved no map"
print("every knob ran:", len(knobs), f"({restated} restating the reference: exactly zero)")
# The knobs that set no key simulate reads, and only they, are analysed on the reference's stream
# (docs/accuracy-cost.md): the MR model and the slice.
shared = {name for (name, bed), r in rows.items() if r["shares_simulation_of"] == "reference"}
expected = {"mr_frozen_motion", "mr_no_t2star", "mr_tophat_slice", "slice_2mm", "slice_10mm"}
assert shared == expected, f"shared {sorted(shared)}, expected {sorted(expected)}"
simulations = len(rows) - len(shared)
assert simulations == 17, simulations
print(f"{len(rows)} rows from {simulations} simulations; shared: {sorted(shared)}")
PYEOF
echo "PASS accuracy_knobs"
