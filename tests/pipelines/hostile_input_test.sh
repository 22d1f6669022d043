#!/usr/bin/env bash
# Hostile input: each case must end with its exit code, exactly one error line naming what is
# wrong, and no output that looks complete (neither the file nor its .partial). One case per kind:
# states at the door, step counts, resources, empty results, non-finite frames, outputs onto
# inputs, a full disk, and arguments that scripts must take as data.
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
HOSTILE="$PY $SRC/tests/pipelines/hostile_files.py"
DEM="$SRC/scenes/dem_small.toml"
PLUG="$SRC/scenes/kinematic_plug.toml"
MRPLUG="$SRC/tests/mrsim/scenes/kinematic_plug.toml"
SMALL=(--set particles.count=150 --set run.duration_s=0.1)

# --- At the door: states, packing, step counts, resources --------------------------------------
BED=(--scene "$DEM" --set particles.count=32 --set run.duration_s=0.002)
$HOSTILE state "$WORK/good.h5" 32 none
$HOSTILE state "$WORK/nan.h5" 32 nan
$HOSTILE state "$WORK/huge.h5" 32 1e300
refuse 2 "nan.h5: /state/position: particle 16 (row 16) has z = nan" "$WORK/r.h5" \
  "$BIN/simulate" "${BED[@]}" --set particles.from_file="$WORK/nan.h5" --record "$WORK/r.h5"
refuse 2 "huge.h5: /state/position: particle 16 (row 16) at (-0.00225, -0.00225, 1e+300) m is outside the domain" \
  "$WORK/r.h5" "$BIN/simulate" "${BED[@]}" --set particles.from_file="$WORK/huge.h5" --record "$WORK/r.h5"
refuse 2 "particles.count = 40, but $WORK/good.h5 holds 32 particles" "$WORK/r.h5" \
  "$BIN/simulate" "${BED[@]}" --set particles.count=40 --set particles.from_file="$WORK/good.h5" --record "$WORK/r.h5"
refuse 2 "run.duration_s = 1e+30 s" "$WORK/r.h5" \
  "$BIN/simulate" "${BED[@]}" --set run.duration_s=1e30 --set output.frames.interval_s=1e20 --set particles.from_file="$WORK/good.h5" --record "$WORK/r.h5"
refuse 2 "output.frames.interval_s = 1e-300: gives 1e+299 frames over the run, more than can be counted" "$WORK/k.h5" \
  "$BIN/simulate" --scene "$PLUG" "${SMALL[@]}" --set output.frames.interval_s=1e-300 --record "$WORK/k.h5"
mkdir "$WORK/scene_dir.toml"
refuse 2 "scene_dir.toml: is a directory, not a scene" "$WORK/k.h5" \
  "$BIN/simulate" --scene "$WORK/scene_dir.toml" --record "$WORK/k.h5"
: >"$WORK/empty.toml"
refuse 2 "empty.toml: the scene file holds no tables or keys" "$WORK/k.h5" \
  "$BIN/simulate" --scene "$WORK/empty.toml" --record "$WORK/k.h5"
refuse 2 "no lattice site of pitch packing.lattice_spacing" "$WORK/p.h5" \
  "$BIN/simulate" --scene "$DEM" --set particles.diameter_m=0.0045 --set contact.neighbour_skin_m=1e-4 \
  --pack "$WORK/p.h5"
refuse 2 "motion.velocity_m_s = 1.7e+308" "$WORK/k.h5" \
  "$BIN/simulate" --scene "$PLUG" "${SMALL[@]}" --set motion.velocity_m_s=1.7e308 --record "$WORK/k.h5"
refuse 2 "--hwm -1: must be at least 1" "$WORK/k.h5" \
  "$BIN/simulate" --scene "$PLUG" "${SMALL[@]}" --publish "$(ipc_endpoint hwm)" --hwm -1 --record "$WORK/k.h5"
# 10^9 particles: 8 GB per coordinate array; the address space is capped so that it fails at once.
refuse 6 "out of memory" "$WORK/big.h5" \
  bash -c 'ulimit -v 2000000; exec "$@"' - "$BIN/simulate" --scene "$DEM" --set particles.count=1000000000 \
  --pack "$WORK/big.h5"

# --- Empty results and non-finite frames -------------------------------------------------------
"$BIN/simulate" --scene "$PLUG" "${SMALL[@]}" --record "$WORK/rec.h5" >/dev/null 2>&1
refuse 2 "the frame1 map is defined at no pixel" "$WORK/avg.h5" \
  "$BIN/average" --scene "$PLUG" "${SMALL[@]}" --set slice.centre_y_m=1.0 --from "$WORK/rec.h5" \
  --out "$WORK/avg.h5"
cp "$WORK/rec.h5" "$WORK/nanframe.h5"
$HOSTILE poke "$WORK/nanframe.h5" frames/position 3 10 2 nan
refuse 4 "nanframe.h5: frame #3: particle 10 has position z = nan (not finite)" "$WORK/avg.h5" \
  "$BIN/average" --scene "$PLUG" "${SMALL[@]}" --from "$WORK/nanframe.h5" --out "$WORK/avg.h5"
cp "$WORK/rec.h5" "$WORK/nanvelocity.h5"
$HOSTILE poke "$WORK/nanvelocity.h5" frames/velocity 4 11 0 nan
refuse 4 "nanvelocity.h5: frame #4: particle 11 has velocity x = nan (not finite)" "$WORK/avg.h5" \
  "$BIN/average" --scene "$PLUG" "${SMALL[@]}" --from "$WORK/nanvelocity.h5" --out "$WORK/avg.h5"
cp "$WORK/rec.h5" "$WORK/negradius.h5"
$HOSTILE poke "$WORK/negradius.h5" particles/radius 0 7 0 -6e-4
refuse 4 "particle 7 has radius -0.0006 m" "$WORK/avg.h5" \
  "$BIN/average" --scene "$PLUG" "${SMALL[@]}" --from "$WORK/negradius.h5" --out "$WORK/avg.h5"
cp "$WORK/rec.h5" "$WORK/zeroradius.h5"
$HOSTILE poke "$WORK/zeroradius.h5" particles/radius 0 7 0 0
refuse 4 "particle 7 has radius 0 m" "$WORK/avg.h5" \
  "$BIN/average" --scene "$PLUG" "${SMALL[@]}" --from "$WORK/zeroradius.h5" --out "$WORK/avg.h5"
MR=(--scene "$MRPLUG" --set particles.count=150 --set mr.averages=1 --set map.nz=8 --set run.stop_after_mr=true)
"$BIN/simulate" "${MR[@]}" --set motion.velocity_m_s=100 --record "$WORK/fast.h5" --record-mr >/dev/null 2>&1
refuse 2 "the mr_type map is defined at no pixel: 1200 of 1200 particle-excitations dropped" "$WORK/mr.h5" \
  "$BIN/mrsim" "${MR[@]}" --set motion.velocity_m_s=100 --from "$WORK/fast.h5" --out "$WORK/mr.h5"
"$BIN/simulate" "${MR[@]}" --record "$WORK/slow.h5" --record-mr >/dev/null 2>&1
$HOSTILE poke "$WORK/slow.h5" mr_windows/position 5 3 0 inf
refuse 4 "slow.h5: mr #5: particle 3 has position x = inf (not finite)" "$WORK/mr.h5" \
  "$BIN/mrsim" "${MR[@]}" --from "$WORK/slow.h5" --out "$WORK/mr.h5"

# --- Outputs onto inputs, unwritable outputs before the work -----------------------------------
# --pack and --checkpoint are tried (their PATH.partial created) before any settling or stepping.
mkdir "$WORK/bed_dir.h5"
refuse 3 "--pack $WORK/bed_dir.h5: is a directory" "$WORK/none.h5" \
  "$BIN/simulate" --scene "$DEM" --pack "$WORK/bed_dir.h5"
LONG="$WORK/$(printf 'c%.0s' {1..250}).h5"  # its PATH.partial is longer than a file name may be
refuse 3 "cannot create $LONG.partial: File name too long" "$LONG" \
  "$BIN/simulate" "${BED[@]}" --set particles.from_file="$WORK/good.h5" --checkpoint "$LONG"
"$BIN/average" --scene "$PLUG" "${SMALL[@]}" --from "$WORK/rec.h5" --out "$WORK/map.h5" >/dev/null 2>&1
cp "$WORK/map.h5" "$WORK/map2.h5"
sum_before=$(md5sum <"$WORK/rec.h5")
refuse 3 "--out $WORK/rec.h5: is the same file as the input --from" "$WORK/none.h5" \
  "$BIN/average" --scene "$PLUG" "${SMALL[@]}" --from "$WORK/rec.h5" --out "$WORK/rec.h5"
[[ $(md5sum <"$WORK/rec.h5") == "$sum_before" ]] || fail "average --out onto --from changed the recording"
refuse 3 "is the same file as the input particles.from_file" "$WORK/none.h5" \
  "$BIN/simulate" "${BED[@]}" --set particles.from_file="$WORK/good.h5" --record "$WORK/./good.h5"
refuse 3 "--csv $WORK/map2.h5: is the same file as the input map" "$WORK/none.csv" \
  "$BIN/compare" --reference "$WORK/map.h5:particle_tophat" "$WORK/map2.h5" --csv "$WORK/map2.h5"
refuse 3 "is the same file as the input --from" "$WORK/none.h5" \
  "$BIN/mrsim" "${MR[@]}" --from "$WORK/fast.h5" --out "$WORK/fast.h5"
refuse 3 "directory $WORK/missing does not exist" "$WORK/missing/bed.h5" \
  "$BIN/simulate" --scene "$DEM" --pack "$WORK/missing/bed.h5"
$PY "$SRC/tests/pipelines/check_maps.py" plug "$WORK/map2.h5" 0.1 1 >/dev/null || fail "map2.h5 was damaged"
# A 100 s run: a refusal that came after the first step would time the test out.
LONGRUN=(--scene "$DEM" --set particles.count=32 --set run.duration_s=100 --set particles.from_file="$WORK/good.h5")
refuse 3 "--checkpoint $WORK/missing/c.h5: directory $WORK/missing does not exist" "$WORK/missing/c.h5" \
  "$BIN/simulate" "${LONGRUN[@]}" --checkpoint "$WORK/missing/c.h5"
refuse 3 "--checkpoint $WORK/missing/k.h5: directory $WORK/missing does not exist" "$WORK/missing/k.h5" \
  "$BIN/simulate" --scene "$PLUG" --set run.duration_s=100 --checkpoint "$WORK/missing/k.h5" \
  --checkpoint-interval-s 1
refuse 3 "--checkpoint $WORK/missing/a.h5: directory $WORK/missing does not exist" "$WORK/missing/a.h5" \
  "$BIN/average" --scene "$PLUG" "${SMALL[@]}" --from "$WORK/rec.h5" --out "$WORK/avg.h5" \
  --checkpoint "$WORK/missing/a.h5"
readonly_dir "$WORK/ro"
if [[ -n $RO_DIR ]]; then
  refuse 3 "--pack $RO_DIR/bed.h5: cannot write in $RO_DIR" "$RO_DIR/bed.h5" \
    "$BIN/simulate" --scene "$DEM" --pack "$RO_DIR/bed.h5"
  refuse 3 "--checkpoint $RO_DIR/c.h5: cannot write in $RO_DIR" "$RO_DIR/c.h5" \
    "$BIN/simulate" "${LONGRUN[@]}" --checkpoint "$RO_DIR/c.h5"
  refuse 3 "--record $RO_DIR/r.h5: cannot write in $RO_DIR" "$RO_DIR/r.h5" \
    "$BIN/simulate" "${LONGRUN[@]}" --record "$RO_DIR/r.h5"
  refuse 3 "--out $RO_DIR/mr.h5: cannot write in $RO_DIR" "$RO_DIR/mr.h5" \
    "$BIN/mrsim" "${MR[@]}" --from "$WORK/slow.h5" --out "$RO_DIR/mr.h5"
  refuse 3 "--figures $RO_DIR/figs: cannot create the directory" "$RO_DIR/figs" \
    "$BIN/compare" --reference "$WORK/map.h5:particle_tophat" "$WORK/map2.h5" --figures "$RO_DIR/figs"
  refuse 3 "--figures $RO_DIR: $RO_DIR/maps.png: cannot write the figure" "$RO_DIR/maps.png" \
    "$BIN/compare" --reference "$WORK/map.h5:particle_tophat" "$WORK/map2.h5" --figures "$RO_DIR"
fi

# --- A full disk: a small tmpfs where this user may mount one, else the file size limit --------
FULL=$WORK/full
if full_dir "$FULL"; then
  dd if=/dev/zero of="$FULL/fill" bs=4k count=16 2>/dev/null || true  # fills it
  refuse 6 "writing the CSV failed: No space left on device" "$FULL/t.csv" \
    "$BIN/compare" --reference "$WORK/map.h5:particle_tophat" "$WORK/map2.h5" --csv "$FULL/t.csv"
  rm -f "$FULL/fill"
  dd if=/dev/zero of="$FULL/fill" bs=4k count=11 2>/dev/null  # 20 kB left: the map's close fails
  refuse 6 "the disk (or the file size limit) is full" "$FULL/avg.h5" \
    "$BIN/average" --scene "$PLUG" --set run.duration_s=0.1 --from "$WORK/rec.h5" --out "$FULL/avg.h5"
  refuse 6 "the disk (or the file size limit) is full" "$FULL/rec.h5" \
    "$BIN/simulate" --scene "$PLUG" --set particles.count=1500 --set run.duration_s=0.5 --record "$FULL/rec.h5"
  mkdir "$FULL/figs"
  dd if=/dev/zero of="$FULL/fill2" bs=4k count=16 2>/dev/null || true  # full again
  refuse 6 "$FULL/figs/maps.png: cannot write the figure (No space left on device)" "$FULL/figs/maps.png" \
    "$BIN/compare" --reference "$WORK/map.h5:particle_tophat" "$WORK/map2.h5" --figures "$FULL/figs"
  [[ -z $(ls -A "$FULL/figs") ]] || fail "a figure onto a full disk left $(ls "$FULL/figs")"
else
  echo "full disk: cannot mount a tmpfs here; using the file size limit (ulimit -f) instead"
  refuse 6 "writing the CSV failed: File too large" "$FULL/t.csv" \
    bash -c 'ulimit -f 0; exec "$@"' - "$BIN/compare" --reference "$WORK/map.h5:particle_tophat" "$WORK/map2.h5" \
    --csv "$FULL/t.csv"
  refuse 6 "the disk (or the file size limit) is full" "$FULL/avg.h5" \
    bash -c 'ulimit -f 16; exec "$@"' - "$BIN/average" --scene "$PLUG" --from "$WORK/rec.h5" --out "$FULL/avg.h5"
  refuse 6 "the disk (or the file size limit) is full" "$FULL/rec.h5" \
    bash -c 'ulimit -f 64; exec "$@"' - "$BIN/simulate" --scene "$PLUG" --set particles.count=1500 \
    --set run.duration_s=0.5 --record "$FULL/rec.h5"
  refuse 6 "maps.png: cannot write the figure (File too large)" "$FULL/figs/maps.png" \
    bash -c 'ulimit -f 0; exec "$@"' - "$BIN/compare" --reference "$WORK/map.h5:particle_tophat" "$WORK/map2.h5" \
    --figures "$FULL/figs"
fi

# --- Commas are data: a repeated option's value or path arrives whole ---------------------------
cp "$WORK/good.h5" "$WORK/bed,1.h5"
"$BIN/simulate" "${BED[@]}" --set "particles.from_file=$WORK/bed,1.h5" --record "$WORK/comma.h5" >/dev/null \
  2>"$WORK/comma.err" || fail "a state file named with a comma: $(cat "$WORK/comma.err")"
refuse 2 "motion.velocity_m_s" "$WORK/k.h5" \
  "$BIN/simulate" --scene "$PLUG" "${SMALL[@]}" --set "motion.velocity_m_s=0.1,0.2" --record "$WORK/k.h5"
cp "$WORK/map2.h5" "$WORK/map,2.h5"
"$BIN/compare" --reference "$WORK/map.h5:particle_tophat" "$WORK/map,2.h5:particle_tophat" >"$WORK/comma.out" \
  2>"$WORK/comma.err" || fail "compare of a map named with a comma: $(cat "$WORK/comma.err")"
grep -q -F "map,2.h5" "$WORK/comma.out" || fail "the map named map,2.h5 is not in the table"

# A control character in a text value (a path) is stored escaped: the recording's scene reads back.
cp "$WORK/good.h5" "$WORK/bed"$'\x01'"ctl.h5"
"$BIN/simulate" "${BED[@]}" --set "particles.from_file=$WORK/bed"$'\x01'"ctl.h5" --record "$WORK/ctl.h5" >/dev/null \
  2>"$WORK/ctl.err" || fail "a state file named with a control character: $(cat "$WORK/ctl.err")"
PYTHONPATH="$SRC/python" $PY - "$WORK/ctl.h5" "$WORK/bed"$'\x01'"ctl.h5" <<'PY' || fail "the stored scene does not read back"
import sys, tomllib
from fluidbed_mr import open_recording
scene = tomllib.loads(open_recording(sys.argv[1]).scene_toml)
assert scene["particles"]["from_file"] == sys.argv[2], scene["particles"]["from_file"]
PY

# --- Scripts take data as data --------------------------------------------------------------------
cd "$WORK"
inject='__import__("os").system("touch injected_py") or 0.06'
refuse 2 "--duration '$inject': not a positive number" "$WORK/umf/umf_sweep.csv" \
  env FBMR_BIN="$BIN" bash "$SRC/pipelines/umf-sweep.sh" --bed "$WORK/good.h5" --out "$WORK/umf" --duration "$inject"
[[ ! -e injected_py ]] || fail "umf-sweep.sh ran its --duration argument as python"
refuse 2 "is not a positive integer" "$WORK/none" \
  env BUILD_DIR="$BUILD" bash "$SRC/pipelines/bench-stream.sh" 100 '1; system("touch injected_awk")'
[[ ! -e injected_awk ]] || fail "bench-stream.sh ran its argument as awk"
# A map whose name has a '$' (mathtext) and one named like an option, two maps of one method so
# the file names reach the figure labels.
cp "$WORK/map.h5" "$WORK/cost\$^\$1.h5"
cp "$WORK/map.h5" "$WORK/--out=X.h5"
"$BIN/compare" --reference="$WORK/map.h5:particle_tophat" --figures="$WORK/figs" -- "$WORK/cost\$^\$1.h5:particle_tophat" \
  "--out=X.h5:particle_tophat" >"$WORK/figs.out" 2>"$WORK/figs.err" || fail "compare --figures: $(cat "$WORK/figs.err")"
ls "$WORK"/figs/*.png >/dev/null || fail "compare --figures wrote no PNG"
grep -q -- "--out=X.h5" "$WORK/figs.out" || fail "the map named --out=X.h5 is not in the table"
echo "PASS hostile_input"
