#!/usr/bin/env bash
# Benchmark (not a test): what a run pays for what it does not use (docs/accuracy-cost.md,
# "Effects that are off"). simulate's wall time (its summary line) for one scene with one effect
# switched on at a time and nobody using it, against the same scene without it:
#   kinematic (prescribed motion, the paper's 30,250 particles, 8 mr windows):
#     base      no [mr] table, no outputs
#     mr        an [mr] table (mr windows sampled every sample_interval_s), no outputs
#     mr+pub    the same, published over ipc to nobody (--publish, --wait 0)
#     mr+avg    the same, published to `average` alone (it subscribes to frames, not mr)
#     record    no [mr], --record (an effect in use: what recording costs)
#   DEM (scenes/dem_small.toml, packed here):
#     base      as the scene is
#     mr        with an [mr] table, no outputs
# Each case runs REPEATS times round-robin (default 3); the table gives the best and the median
# (simulate's summary has 10 ms resolution), the ratio to the scene's base case where that is
# long enough to divide by, and the 1-minute load before each round.
#   pipelines/bench-effects.sh [REPEATS]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bin=${BUILD_DIR:-$here/build}/bin
repeats=${1:-3}
[[ $repeats =~ ^[1-9][0-9]*$ ]] || { echo "bench-effects.sh: error: REPEATS '$repeats' is not a positive integer" >&2; exit 2; }
work=$(mktemp -d)
pids=()
trap 'for p in "${pids[@]:-}"; do kill "$p" 2>/dev/null || true; done; rm -rf "$work"' EXIT

kin=(--scene "$here/scenes/kinematic_plug.toml" --set particles.count=30250 --set run.duration_s=0.09
     --set output.frames.interval_s=0.01)
mr=(--set mr.averages=1 --set map.nz=8)
"$bin/simulate" --scene "$here/scenes/dem_small.toml" --pack "$work/dem_bed.h5" >/dev/null 2>&1
dem=(--scene "$here/scenes/dem_small.toml" --set particles.from_file="$work/dem_bed.h5" --set run.duration_s=0.1)

# run_case NAME: one run of a case; prints simulate's wall seconds.
run_case() {
  local out=$work/$1.out
  case $1 in
    kin_base) "$bin/simulate" "${kin[@]}" >"$out" 2>/dev/null ;;
    kin_mr) "$bin/simulate" "${kin[@]}" "${mr[@]}" >"$out" 2>/dev/null ;;
    kin_mr_pub) "$bin/simulate" "${kin[@]}" "${mr[@]}" --publish "ipc://$work/nobody.ipc" >"$out" 2>/dev/null ;;
    kin_mr_avg)
      "$bin/average" "${kin[@]}" "${mr[@]}" --from "ipc://$work/avg.ipc" --out "$work/avg.h5" >/dev/null 2>&1 &
      pids=($!)
      "$bin/simulate" "${kin[@]}" "${mr[@]}" --publish "ipc://$work/avg.ipc" --wait 1 >"$out" 2>/dev/null
      wait "${pids[0]}"; pids=(); rm -f "$work/avg.h5" ;;
    kin_record) "$bin/simulate" "${kin[@]}" --record "$work/rec.h5" >"$out" 2>/dev/null; rm -f "$work/rec.h5" ;;
    dem_base) "$bin/simulate" "${dem[@]}" >"$out" 2>/dev/null ;;
    dem_mr) "$bin/simulate" "${dem[@]}" "${mr[@]}" >"$out" 2>/dev/null ;;
  esac
  sed -nE 's/.* ([0-9.]+) s wall.*/\1/p' "$out" | tail -1
}

cases=(kin_base kin_mr kin_mr_pub kin_mr_avg kin_record dem_base dem_mr)
declare -A times=()
for ((r = 1; r <= repeats; r++)); do
  echo "round $r of $repeats, load $(cut -d' ' -f1 /proc/loadavg)" >&2
  for c in "${cases[@]}"; do
    t=$(run_case "$c")
    [[ -n $t ]] || { echo "bench-effects.sh: $c printed no wall time: $(cat "$work/$c.out")" >&2; exit 1; }
    times[$c]="${times[$c]:-} $t"
  done
done
printf '%-12s %10s %10s %10s\n' case best_s median_s vs_base
for c in "${cases[@]}"; do
  base=${c%%_*}_base
  /usr/bin/python3 -c '
import statistics, sys
name, mine, base = sys.argv[1], [float(x) for x in sys.argv[2].split()], [float(x) for x in sys.argv[3].split()]
ratio = f"{min(mine) / min(base):10.3f}" if min(base) >= 0.05 else "  base < 0.05 s"
print(f"{name:12s} {min(mine):10.3f} {statistics.median(mine):10.3f} {ratio}")' \
    "$c" "${times[$c]}" "${times[$base]}"
done
