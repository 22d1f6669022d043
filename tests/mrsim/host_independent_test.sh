#!/usr/bin/env bash
# mrsim's arithmetic does not depend on the build host: its own code (the fbmr libraries linked
# into the executable) holds no fused multiply-add and no instruction beyond the x86-64 baseline
# that would change the order of its sums (AVX's wider vectors change an OpenMP simd reduction).
set -euo pipefail
source "$2/tests/pipelines/lib.sh" "$@"
command -v objdump >/dev/null || fail "objdump (binutils) is needed"
[[ $(uname -m) == x86_64 ]] || { echo "PASS mrsim_host_independent (not x86-64: -ffp-contract=off is the guard)"; exit 0; }
objdump -d --no-show-raw-insn "$BIN/mrsim" >"$WORK/mrsim.s"
fma=$(grep -cE '\svfn?m(add|sub)[0-9]{3}' "$WORK/mrsim.s" || true)
ymm=$(grep -c '%ymm' "$WORK/mrsim.s" || true)
[[ $fma -eq 0 ]] || fail "mrsim holds $fma fused multiply-adds: its results would depend on the build host"
[[ $ymm -eq 0 ]] || fail "mrsim uses AVX registers in $ymm instructions: built for the build host's CPU"
echo "PASS mrsim_host_independent"
