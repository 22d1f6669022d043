#!/usr/bin/env bash
# mrsim benchmark: the paper's full acquisition (2048 excitations x 30,250 particles x 339
# instants x 3 flow values) fed from in-memory kinematic positions, 1 and 2 threads.
#   pipelines/bench-mrsim.sh [extra mrsim_bench options, e.g. --windows 256]
#   BUILD_DIR=build pipelines/bench-mrsim.sh
# Prints mrsim wall and CPU time, particle-intervals/s and peak RSS per thread count. On a shared
# machine, read the CPU figures: wall time then measures the other users too.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bin=${BUILD_DIR:-$here/build}/bin
[[ -x $bin/mrsim_bench ]] || { echo "bench-mrsim.sh: $bin/mrsim_bench not found: build the mrsim_bench target" >&2; exit 2; }
echo "bench-mrsim.sh: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)" >&2
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
exec "$bin/mrsim_bench" --threads 1,2 "$@"
