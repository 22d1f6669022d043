#!/usr/bin/env bash
# The paper's central finding on the gulf_stream field: one simulate run feeds mrsim and average
# at once; the MR-type map agrees with the particle_volume_gaussian average (compare, eq 11-12).
set -euo pipefail
source "$2/tests/pipelines/lib.sh" "$@"
SCENE="$SRC/tests/mrsim/scenes/kinematic_gulf_stream.toml"
EP=$(ipc_endpoint gulf)
"$BIN/mrsim" --scene "$SCENE" --from "$EP" --out "$WORK/mr.h5" --timeout-s 60 2>"$WORK/mr.err" &
MRPID=$!; PIDS+=("$MRPID")
"$BIN/average" --scene "$SCENE" --from "$EP" --out "$WORK/avg.h5" --methods particle_volume_gaussian \
  --timeout-s 60 2>"$WORK/avg.err" &
AVPID=$!; PIDS+=("$AVPID")
"$BIN/simulate" --scene "$SCENE" --publish "$EP" --wait 2 >/dev/null 2>&1
wait_ok "$MRPID" "mrsim: $(cat "$WORK/mr.err")"
wait_ok "$AVPID" "average: $(cat "$WORK/avg.err")"
"$BIN/compare" --reference "$WORK/mr.h5:mr_type" "$WORK/avg.h5" --zmax-m 0.027 --csv "$WORK/table.csv" | tee "$WORK/table.txt"
$PY - "$WORK/table.csv" <<'PY'
import csv, sys
row = next(r for r in csv.DictReader(open(sys.argv[1])) if r["method"] == "particle_volume_gaussian")
dv2, tol = float(row["squared_difference_m2_s2"]), 1e-4  # RMS difference below 1 cm/s at V = 0.1 m/s
print(f"mr_type vs particle_volume_gaussian: dv^2 = {dv2:.3g} m^2/s^2 over {row['pixels']} pixels "
      f"(RMS {dv2 ** 0.5 * 1e3:.2f} mm/s), tolerance {tol:g}")
sys.exit(0 if dv2 < tol else 1)
PY
echo "PASS mrsim_gulf_stream"
