#!/usr/bin/env bash
# The accuracy-cost workflow end to end (pipelines/accuracy-cost.sh -> Snakemake) on the tiny
# coupled bed with two knob settings: the CSV has every column and a row per run, the reference
# against itself deviates by exactly zero, a knob that changes only the MR model (T2* off)
# changes only the MR-type map, every run acquired member 0 of the 2 that --members 2 asks for, and
# the plot is written. T2* off changes nothing simulate reads: it is a variant of the reference's
# bed-0 member (docs/stream.md, "Analyses that share a stream"), with the reference's cost and
# recording and no simulation of its own, and its maps equal a separate member of its own bit for
# bit; the coupling knob sets keys simulate reads and runs its own. Run again with a shareable knob
# the finished reference did not analyse (frozen motion), that knob simulates on its own.
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
source "$(dirname "$0")/resume_lib.sh"
export BUILD_DIR="$BUILD"
"$SRC/pipelines/accuracy-cost.sh" --scene "$SRC/tests/pipelines/scenes/coupled_tiny.toml" \
  --preset "$SRC/tests/pipelines/scenes/accuracy_tiny_preset.toml" --only "gas2_refresh10 mr_no_t2star" \
  --cores 2 --members 2 --out "$WORK/acc" >"$WORK/acc.log" 2>&1 || { cat "$WORK/acc.log"; fail "accuracy-cost.sh failed"; }
[[ -s $WORK/acc/accuracy.png ]] || fail "no accuracy.png"
for run in reference/bed0 reference/bed1 gas2_refresh10/bed0 mr_no_t2star/bed0; do
  grep -qx "members=2" "$WORK/acc/$run/timing.txt" && grep -qx "member=0" "$WORK/acc/$run/timing.txt" \
    || fail "$run: timing.txt does not say member 0 of 2: $(tr '\n' ' ' <"$WORK/acc/$run/timing.txt")"
done
for line in "key fluid.drag" "key mr.excitation_interval_s" "table fluid present"; do
  grep -qx "$line" "$WORK/acc/sharing_reads.txt" || fail "simulate --list-read-keys lacks '$line'"
done
grep -qx "mr_no_t2star shared" "$WORK/acc/sharing.txt" || fail "mr_no_t2star is not shared: $(cat "$WORK/acc/sharing.txt")"
grep -q "^gas2_refresh10 own: fluid.steps_per_particle_step: simulate reads it" "$WORK/acc/sharing.txt" \
  || fail "gas2_refresh10 is not its own run: $(cat "$WORK/acc/sharing.txt")"
grep -qx "mr_no_t2star mr.t2star=false" "$WORK/acc/reference/bed0/variants.txt" || fail "reference/bed0 ran without the variant"
[[ ! -e $WORK/acc/mr_no_t2star/bed0/member.log && ! -e $WORK/acc/mr_no_t2star/bed0/simulate.out ]] \
  || fail "mr_no_t2star simulated on its own"
[[ -e $WORK/acc/gas2_refresh10/bed0/simulate.out ]] || fail "gas2_refresh10 did not simulate"
# The shared variant against a member of its own on the same bed: the same bits. It runs in a
# folder of the workflow's name, so that its scene (particles.from_file) is the same text too.
mkdir -p "$WORK/own/reference/bed0"
ln -s "$WORK/acc/bed0.h5" "$WORK/own/reference/bed0/bed.h5"
(cd "$WORK/own" && "$SRC/pipelines/study/run-member.sh" "$BIN" reference/bed0 2 0 2 \
  --scene "$SRC/tests/pipelines/scenes/coupled_tiny.toml" --preset "$SRC/tests/pipelines/scenes/accuracy_tiny_preset.toml" \
  --set mr.t2star=false) >"$WORK/own.log" 2>&1 || { tail -5 "$WORK/own.log"; fail "the separate mr_no_t2star member failed"; }
same_files "$WORK/own/reference/bed0" "$WORK/acc/mr_no_t2star/bed0"
$PY - "$WORK/acc/accuracy.csv" <<'PYEOF'
import csv, math, sys
rows = {(r["run"], r["bed"]): r for r in csv.DictReader(open(sys.argv[1]))}
assert set(rows) == {("reference", "bed0"), ("reference", "bed1"), ("gas2_refresh10", "bed0"),
                     ("mr_no_t2star", "bed0")}, sorted(rows)
maps = ["mr_type", "frame1", "frame2", "particle_tophat", "particle_gaussian", "particle_volume_gaussian"]
columns = (["run", "bed", "wall_h_per_simulated_s", "shares_simulation_of", "simulated_s", "pressure_drop_mean_pa", "pressure_drop_std_pa",
            "bed_height_mean_m", "table5_pixels"] + [f"d2_{m}_m2_s2" for m in maps] + [f"pixels_{m}" for m in maps]
           + [f"table5_{m}_m2_s2" for m in maps[1:]])
for key, r in rows.items():
    missing = [c for c in columns if c not in r or (r[c] == "" and c != "shares_simulation_of")]
    assert not missing, f"{key}: columns missing {missing}"
    assert float(r["wall_h_per_simulated_s"]) > 0 and math.isfinite(float(r["pressure_drop_mean_pa"])), r
ref = rows[("reference", "bed0")]
assert all(float(ref[f"d2_{m}_m2_s2"]) == 0.0 for m in maps), "the reference against itself is not exactly zero"
noise = rows[("reference", "bed1")]
assert all(float(noise[f"d2_{m}_m2_s2"]) > 0 for m in maps), "a second packing gave the same maps"
t2 = rows[("mr_no_t2star", "bed0")]
assert float(t2["d2_mr_type_m2_s2"]) > 0, "T2* off did not change the MR-type map"
assert all(float(t2[f"d2_{m}_m2_s2"]) == 0.0 for m in maps[1:]), "T2* off changed a particle or frame map"
shares = {k: r["shares_simulation_of"] for k, r in rows.items()}
assert shares == {("reference", "bed0"): "", ("reference", "bed1"): "", ("gas2_refresh10", "bed0"): "",
                  ("mr_no_t2star", "bed0"): "reference"}, shares
for c in ("wall_h_per_simulated_s", "simulated_s", "pressure_drop_mean_pa", "pressure_drop_std_pa", "bed_height_mean_m"):
    assert t2[c] == ref[c], f"mr_no_t2star's {c} is not the reference's simulation's: {t2[c]} != {ref[c]}"
print("accuracy.csv ok:", {k[0] + "/" + k[1]: float(r["d2_mr_type_m2_s2"]) for k, r in rows.items()})
PYEOF
# A shareable knob that the finished reference ran without (left out by --only) runs on its own.
"$SRC/pipelines/accuracy-cost.sh" --scene "$SRC/tests/pipelines/scenes/coupled_tiny.toml" \
  --preset "$SRC/tests/pipelines/scenes/accuracy_tiny_preset.toml" --only "mr_no_t2star mr_frozen_motion" \
  --cores 2 --members 2 --out "$WORK/acc" >"$WORK/acc2.log" 2>&1 || { cat "$WORK/acc2.log"; fail "the second accuracy-cost.sh failed"; }
grep -qx "mr_frozen_motion shared" "$WORK/acc/sharing.txt" || fail "mr_frozen_motion is not shareable"
[[ -e $WORK/acc/mr_frozen_motion/bed0/simulate.out && ! -e $WORK/acc/reference/bed0/variants/mr_frozen_motion ]] \
  || fail "mr_frozen_motion did not run on its own beside the finished reference"
grep -q "^mr_frozen_motion,bed0,[^,]*,," "$WORK/acc/accuracy.csv" || fail "mr_frozen_motion's row says it shares: $(cat "$WORK/acc/accuracy.csv")"
grep -q "^mr_no_t2star,bed0,[^,]*,reference," "$WORK/acc/accuracy.csv" || fail "mr_no_t2star no longer shares"
echo "PASS accuracy_cost"
