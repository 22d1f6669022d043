#!/usr/bin/env bash
# The pressure-drop curve of a free bed and the minimum fluidisation velocity it implies
# (issue 5; docs/physics.md 4.3 and hazard 10). For each superficial velocity U, the packed bed is run
# from rest with a uniform inlet at U; the bed pressure drop (distributor - outlet - gas head) is
# averaged over the second half of each run. Below U_mf the bed is fixed and Delta P grows with U
# (the drag law's fixed-bed line); above it Delta P levels off at the bed's buoyant weight per
# area W/A. U_mf is where the straight line through the fixed-bed points (through the origin,
# least squares, weighted to the Ergun form a U + b U^2) meets the plateau.
#
#   pipelines/umf-sweep.sh [--scene scenes/bubbling_small.toml] [--bed BED.h5] [--out DIR]
#                          [--velocities "0.1 0.2 0.25 0.3 0.35 0.4 0.5"] [--duration 0.06]
#                          [--jobs 2] [--set KEY=VALUE ...]
# Without --bed the scene is packed first (simulate --pack). Prints a table and writes
# DIR/umf_sweep.csv (U, mean Delta P, std, bed height, closed-form fixed-bed Delta P).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bin=${FBMR_BIN:-$here/build/bin}
scene=$here/scenes/bubbling_small.toml
bed=""
out=""
velocities="0.1 0.2 0.25 0.3 0.35 0.4 0.5"
duration=0.06
jobs=2
extra=()
while [[ $# -gt 0 ]]; do
  case $1 in
    --scene) scene=$2; shift 2 ;;
    --bed) bed=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --velocities) velocities=$2; shift 2 ;;
    --duration) duration=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --set) extra+=(--set "$2"); shift 2 ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
    *) echo "umf-sweep.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
# Numbers reach python through argv, never inside its program text.
times=$(/usr/bin/python3 -c '
import math, sys
d = float(sys.argv[1])
if not (math.isfinite(d) and d > 0): raise ValueError(d)
print(d / 2, d / 40)' "$duration" 2>/dev/null) || {
  echo "umf-sweep.sh: error: --duration '$duration': not a positive number of seconds" >&2; exit 2; }
read -r settle frame_interval <<<"$times"
for u in $velocities; do
  /usr/bin/python3 -c 'import math, sys; v = float(sys.argv[1]); sys.exit(0 if math.isfinite(v) else 1)' "$u" \
    2>/dev/null || { echo "umf-sweep.sh: error: --velocities: '$u' is not a number" >&2; exit 2; }
done
[[ -n $out ]] || out=$(mktemp -d /tmp/fbmr-umf.XXXXXX)
mkdir -p "$out"
pids=()
cleanup() { for p in "${pids[@]:-}"; do [[ -n $p ]] && kill "$p" 2>/dev/null || true; done; }
trap cleanup EXIT
if [[ -z $bed ]]; then
  bed=$out/bed.h5
  echo "umf-sweep: packing $scene -> $bed" >&2
  "$bin/simulate" --scene "$scene" "${extra[@]}" --pack "$bed" >"$out/pack.out"
  cat "$out/pack.out"
fi
# One process per velocity, `jobs` at a time, one thread each (the runs are independent).
run_one() {
  local u=$1
  OMP_NUM_THREADS=1 "$bin/simulate" --scene "$scene" "${extra[@]}" --set particles.from_file="$bed" \
    --set fluid.inlet_profile=uniform --set fluid.superficial_velocity_m_s="$u" \
    --set run.duration_s="$duration" --set run.settle_s="$settle" --set output.frames.interval_s="$frame_interval" \
    --record "$out/u_$u.h5" >"$out/u_$u.out" 2>"$out/u_$u.err"
}
for u in $velocities; do
  while [[ $(jobs -rp | wc -l) -ge $jobs ]]; do sleep 1; done
  echo "umf-sweep: U = $u m/s" >&2
  run_one "$u" &
  pids+=($!)
done
fail=0
for p in "${pids[@]}"; do wait "$p" || fail=1; done
pids=()
if [[ $fail != 0 ]]; then
  for u in $velocities; do [[ -s $out/u_$u.err ]] && grep -h "error" "$out/u_$u.err" >&2 || true; done
  echo "umf-sweep: a run failed (logs in $out)" >&2
  exit 1
fi
/usr/bin/python3 - "$out" "$scene" $velocities <<'PYEOF'
import sys, h5py, numpy as np, tomllib
out, scene_path, *names = sys.argv[1:]
us = [float(u) for u in names]
rows = []
for u in us:
    f = h5py.File(f"{out}/u_{names[us.index(u)]}.h5", "r")
    d = f["diagnostics"]
    t = d["time"][()]
    keep = t >= t[-1] / 2
    dp = d["pressure_drop"][()][keep]
    rows.append((u, dp.mean(), dp.std(), np.median(d["bed_height"][()][keep])))
# Bed weight per area, buoyancy-corrected, from the scene.
with open(scene_path, "rb") as fh:
    sc = tomllib.load(fh)
n = sc["particles"]["count"]; d_p = sc["particles"].get("diameter_m", 1.2e-3)
rho_p = sc["particles"].get("density_kg_m3", 900.0); R = sc["bed"]["diameter_m"] / 2
g = 9.81; rho_g = 1.168
w_over_a = n * np.pi / 6 * d_p**3 * (rho_p - rho_g) * g / (np.pi * R * R)
# U_mf: the fixed-bed points (Delta P < 0.85 W/A) fitted with a U + b U^2, intersected with W/A.
u = np.array([r[0] for r in rows]); p = np.array([r[1] for r in rows])
fixed = p < 0.85 * w_over_a
umf = float("nan")
if fixed.sum() >= 2:
    A = np.stack([u[fixed], u[fixed] ** 2], axis=1)
    a, b = np.linalg.lstsq(A, p[fixed], rcond=None)[0]
    roots = np.roots([b, a, -w_over_a])
    roots = [r.real for r in roots if abs(r.imag) < 1e-12 and r.real > 0]
    umf = min(roots) if roots else float("nan")
plateau = p[~fixed].mean() if (~fixed).any() else float("nan")
with open(f"{out}/umf_sweep.csv", "w") as fh:
    fh.write("superficial_velocity_m_s,pressure_drop_pa,pressure_drop_std_pa,bed_height_m\n")
    for r in rows:
        fh.write(f"{r[0]:.6g},{r[1]:.6g},{r[2]:.6g},{r[3]:.6g}\n")
print(f"{'U [m/s]':>8} {'dP [Pa]':>9} {'std':>7} {'bed [mm]':>9}")
for r in rows:
    print(f"{r[0]:8.3f} {r[1]:9.2f} {r[2]:7.2f} {r[3]*1e3:9.1f}")
print(f"bed weight per area (buoyancy-corrected) W/A = {w_over_a:.2f} Pa; plateau mean {plateau:.2f} Pa "
      f"({100 * (plateau / w_over_a - 1):+.1f} %)")
print(f"minimum fluidisation velocity U_mf = {umf:.3f} m/s (fixed-bed fit a U + b U^2 meets W/A); "
      f"Beetstra closed form at eps = 0.40: 0.308 m/s")
print(f"table: {out}/umf_sweep.csv")
PYEOF
