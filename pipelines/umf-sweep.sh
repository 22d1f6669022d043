#!/usr/bin/env bash
# The pressure-drop curve of a free bed and the minimum fluidisation velocity it implies
# (docs/physics.md 4.3 and hazard 10). For each superficial velocity U, the packed bed is run from
# rest with a uniform inlet at U; the bed pressure drop (distributor - outlet - gas head) is
# averaged over the last --average-fraction of each run, and the drift of the bed's
# centre-of-mass velocity over that window says whether it was steady. Below U_mf the bed is fixed
# and Delta P follows the drag law's fixed-bed line at the bed's own voidage and height; above it
# Delta P levels off at the bed's buoyant weight per area less what the walls carry. U_mf is where
# the fit a U + b U^2 through the fixed-bed points meets the plateau (pipelines/umf_sweep.py).
#
#   pipelines/umf-sweep.sh [--scene scenes/bubbling_small.toml] [--bed BED.h5] [--out DIR]
#                          [--velocities "0.1 0.2 0.25 0.3 0.35 0.4 0.5"] [--duration 0.2]
#                          [--average-fraction 0.5] [--png PLOT.png] [--jobs 2] [--set KEY=VALUE ...]
# Without --bed the scene is packed first (simulate --pack). Prints a table and writes
# DIR/umf_sweep.csv (per U: mean and sd of Delta P, bed height, both closed forms, the window's
# centre-of-mass drift and inertia, the walls' force) and DIR/umf_sweep.json (bed height, voidage
# and its profile from the wall, the fit, U_mf and its standard error, the plateau).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bin=${FBMR_BIN:-$here/build/bin}
scene=$here/scenes/bubbling_small.toml
bed=""
out=""
velocities="0.1 0.2 0.25 0.3 0.35 0.4 0.5"
duration=0.2
fraction=0.5
png=""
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
    --average-fraction) fraction=$2; shift 2 ;;
    --png) png=$2; shift 2 ;;
    --set) extra+=(--set "$2"); shift 2 ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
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
# The analysis reads the packed bed from DIR/bed.h5.
if [[ -n $bed && $(realpath -- "$bed") != $(realpath -m -- "$out/bed.h5") ]]; then cp -- "$bed" "$out/bed.h5"; fi
pids=()
cleanup() { for p in "${pids[@]:-}"; do [[ -n $p ]] && kill "$p" 2>/dev/null || true; done; }
trap cleanup EXIT
if [[ -z $bed ]]; then
  bed=$out/bed.h5
  rm -f "$bed"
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
# The analysis: pipelines/umf_sweep.py (closed forms at the bed's own voidage and height, the
# plateau from U >= 1.2 U_mf, the walls' share, the drift of each window, U_mf with its error).
png_args=()
[[ -n $png ]] && png_args=(--png "$png")
/usr/bin/python3 "$here/pipelines/umf_sweep.py" "$out" $velocities --average-fraction "$fraction" "${png_args[@]}"
