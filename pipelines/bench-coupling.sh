#!/usr/bin/env bash
# Benchmark (not a test): what the gas costs and what the faster coupling settings cost in accuracy.
#
#   pipelines/bench-coupling.sh [--bed STATE.h5] [--steps 480] [--threads "1 2"] [--work DIR] [--make-bubbling]
#
# 1. Cost, on the paper's 30,250-particle bed (--bed, default /tmp/fbref/e2e/state.h5 from
#    bench-dem-reference.sh, or any simulate --pack output of scenes/paper.toml): coupled_bench
#    runs the same bed DEM-only and coupled in one process, alternately (--repeat 3: the machine's
#    speed drifts), for the paper's steps (gas every particle step, refresh every step) and five
#    fast settings (gas every 2 steps, the acoustic limit; refresh every 10, 20, 40, 80 or 160 steps:
#    only accuracy bounds the refresh interval). Also on the same bed agitated (STATE_agitated.h5,
#    from bench-dem-reference.sh) and fluidised (STATE_bubbling.h5: the paper's run at 2 U_mf,
#    0.2 s from the settled bed; --make-bubbling makes it, ~7 min on 2 cores).
# 2. Accuracy, on the tiny coupled bed (tests/pipelines/scenes/coupled_tiny.toml, packed here): the
#    first 20 ms of fluidisation at 2 U_mf from rest (deterministic: the gas lifts the bed before
#    chaos sets in) for several (gas step, refresh interval) settings against the paper's (1, 1):
#    wall time, rms deviation of the bed pressure drop and of the particle positions at 20 ms.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bin=$here/build/bin
bed=/tmp/fbref/e2e/state.h5
steps=480  # a multiple of every refresh interval below: each run pays its share of refreshes exactly
threads="1 2"
work=""
make_bubbling=0
while [[ $# -gt 0 ]]; do
  case $1 in
    --bed) bed=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    --make-bubbling) make_bubbling=1; shift ;;
    -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
    *) echo "bench-coupling.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
[[ -n $work ]] || work=$(mktemp -d /tmp/fbmr-bench-coupling.XXXXXX)
mkdir -p "$work"
# Threads spin between parallel regions (as MPI ranks poll), unless the caller says otherwise.
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-active}
echo "== cost on the paper bed ($bed), load $(cut -d' ' -f1 /proc/loadavg)"
fast=()
for k in 10 20 40 80 160; do
  f=$work/paper_gas2_refresh$k.toml
  sed "s/^coupling_interval_steps = 1\$/coupling_interval_steps = $k/; s/^steps_per_particle_step = 1 /steps_per_particle_step = 2 /" \
    "$here/scenes/paper.toml" >"$f"
  grep -q "^coupling_interval_steps = $k\$" "$f" && grep -q "^steps_per_particle_step = 2 " "$f" \
    || { echo "bench-coupling.sh: could not derive the fast scenes from scenes/paper.toml" >&2; exit 1; }
  fast+=("$f")
done
# The settled bed and, if present next to it, the same bed agitated to 0.3 m/s rms (a stand-in
# for a bubbling bed's neighbour-list traffic; bench-dem-reference.sh makes both).
beds=("$bed")
agitated=${bed%.h5}_agitated.h5
[[ -s $agitated ]] && beds+=("$agitated")
# The bed fluidised by the paper's run itself: 0.2 s at 2 U_mf from the settled bed (gas every 2
# steps, refresh every 20), without the MR acquisition; its checkpoint is the benchmark state.
bubbling=${bed%.h5}_bubbling.h5
if [[ $make_bubbling == 1 && ! -s $bubbling ]]; then
  sed '/^\[mr\]/,$d' "$here/scenes/paper.toml" >"$work/paper_no_mr.toml"
  echo "-- making $bubbling (0.2 s of the paper's run)"
  "$bin/simulate" --scene "$work/paper_no_mr.toml" --set particles.from_file="$bed" \
    --set fluid.steps_per_particle_step=2 --set fluid.coupling_interval_steps=20 --set run.duration_s=0.2 \
    --set run.settle_s=0 --checkpoint "$bubbling" 2>&1 | tail -1
fi
[[ -s $bubbling ]] && beds+=("$bubbling")
for b in "${beds[@]}"; do
  for t in $threads; do
    for s in "$here/scenes/paper.toml" "${fast[@]}"; do
      echo "-- $(basename "$b"), $(basename "$s")"
      "$bin/coupled_bench" "$b" --scene "$s" --steps "$steps" --threads "$t" --repeat 3 | grep -v '^run '
    done
  done
done

echo "== accuracy on the tiny bed (first 20 ms at 2 U_mf), load $(cut -d' ' -f1 /proc/loadavg)"
tiny=$here/tests/pipelines/scenes/coupled_tiny.toml
[[ -s $work/tiny_bed.h5 ]] || "$bin/simulate" --scene "$tiny" --pack "$work/tiny_bed.h5" >/dev/null 2>&1
for cfg in "1 1" "1 10" "2 2" "2 10" "2 20" "2 40" "2 80" "2 160"; do
  set -- $cfg
  start=$(date +%s.%N)
  OMP_NUM_THREADS=1 "$bin/simulate" --scene "$tiny" --set particles.from_file="$work/tiny_bed.h5" \
    --set fluid.steps_per_particle_step=$1 --set fluid.coupling_interval_steps=$2 --set run.duration_s=0.02 \
    --set output.frames.interval_s=0.0005 --record "$work/tiny_$1_$2.h5" >/dev/null 2>&1
  echo "$1 $2 $(echo "$(date +%s.%N) - $start" | bc)" >>"$work/times.txt"
done
/usr/bin/python3 - "$work" <<'PYEOF'
import sys, h5py, numpy as np
w = sys.argv[1]
times = {tuple(l.split()[:2]): float(l.split()[2]) for l in open(f"{w}/times.txt")}
ref = h5py.File(f"{w}/tiny_1_1.h5", "r")
def ids_sorted(f):
    return f["frames/position"][-1]
pref, dpref = ids_sorted(ref), ref["diagnostics/pressure_drop"][()]
print(f"{'gas every':>9} {'refresh':>8} {'wall s':>7} {'speed-up':>8} {'rms dP dev [Pa]':>16} {'rms position dev at 20 ms [um]':>31}")
for key in [("1", "1"), ("1", "10"), ("2", "2"), ("2", "10"), ("2", "20"), ("2", "40"), ("2", "80"), ("2", "160")]:
    f = h5py.File(f"{w}/tiny_{key[0]}_{key[1]}.h5", "r")
    dp = f["diagnostics/pressure_drop"][()]
    dev = np.sqrt(np.mean((dp - dpref) ** 2))
    pdev = np.sqrt(np.mean(np.sum((ids_sorted(f) - pref) ** 2, axis=1))) * 1e6
    print(f"{key[0]:>9} {key[1]:>8} {times[key]:7.1f} {times[('1','1')] / times[key]:8.2f} {dev:16.3f} {pdev:31.1f}")
print(f"(reference: mean dP over the 20 ms {dpref.mean():.1f} Pa)")
PYEOF
