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
# Each case runs REPEATS times round-robin (default 3), the 1-minute load logged before each run;
# the table gives the best and the median (simulate's summary has 10 ms resolution) and the ratio
# to the scene's base case where that is long enough to divide by. With BASELINE_BUILD_DIR, each
# case also runs with that build's binaries right after this build's, in the same rounds, and the
# table gives both side by side (before/after a change, under the same load).
#   pipelines/bench-effects.sh [REPEATS [BASELINE_BUILD_DIR]]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
builds=("${BUILD_DIR:-$here/build}")
repeats=${1:-3}
[[ $repeats =~ ^[1-9][0-9]*$ ]] || { echo "bench-effects.sh: error: REPEATS '$repeats' is not a positive integer" >&2; exit 2; }
if (($# > 1)); then
  [[ -x $2/bin/simulate ]] || { echo "bench-effects.sh: error: BASELINE_BUILD_DIR '$2' has no bin/simulate" >&2; exit 2; }
  builds+=("$2")
fi
bin=${builds[0]}/bin
work=$(mktemp -d)
pids=()
trap 'for p in "${pids[@]:-}"; do kill "$p" 2>/dev/null || true; done; rm -rf "$work"' EXIT

kin=(--scene "$here/scenes/kinematic_plug.toml" --set particles.count=30250 --set run.duration_s=0.09
     --set output.frames.interval_s=0.01)
mr=(--set mr.averages=1 --set map.nz=8)
"$bin/simulate" --scene "$here/scenes/dem_small.toml" --pack "$work/dem_bed.h5" >/dev/null 2>&1
dem=(--scene "$here/scenes/dem_small.toml" --set particles.from_file="$work/dem_bed.h5" --set run.duration_s=0.1)

# run_case NAME BIN: one run of a case with the binaries in BIN; prints simulate's wall seconds.
run_case() {
  local out=$work/$1.out bin=$2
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
  for c in "${cases[@]}"; do
    for ((b = 0; b < ${#builds[@]}; b++)); do
      echo "round $r of $repeats, $c, build ${builds[b]}: load $(cut -d' ' -f1 /proc/loadavg)" >&2
      t=$(run_case "$c" "${builds[b]}/bin")
      [[ -n $t ]] || { echo "bench-effects.sh: $c printed no wall time: $(cat "$work/$c.out")" >&2; exit 1; }
      times[$c.$b]="${times[$c.$b]:-} $t"
    done
  done
done
for ((b = 0; b < ${#builds[@]}; b++)); do echo "build $b: ${builds[b]} ($("${builds[b]}/bin/simulate" --version))"; done
header="case"
for ((b = 0; b < ${#builds[@]}; b++)); do header+=" best_s.$b median_s.$b vs_base.$b"; done
echo "$header"
for c in "${cases[@]}"; do
  base=${c%%_*}_base
  row=()
  for ((b = 0; b < ${#builds[@]}; b++)); do row+=("${times[$c.$b]}" "${times[$base.$b]}"); done
  /usr/bin/python3 -c '
import statistics, sys
name, runs = sys.argv[1], sys.argv[2:]
cells = []
for mine, base in zip(runs[0::2], runs[1::2]):
    mine, base = [float(x) for x in mine.split()], [float(x) for x in base.split()]
    ratio = f"{min(mine) / min(base):.3f}" if min(base) >= 0.05 else "base<0.05s"
    cells.append(f"{min(mine):10.3f} {statistics.median(mine):10.3f} {ratio:>10s}")
print(f"{name:12s} " + " ".join(cells))' "$c" "${row[@]}"
done
