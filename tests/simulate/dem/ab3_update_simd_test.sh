#!/usr/bin/env bash
# The AB3 pass's update loop (simulate/dem/dem_system.cpp, ab3UpdateRows) must compile to packed
# double arithmetic in both of its clones: a per-row flag or a branch in the loop body keeps GCC
# from vectorising it, and the loop then runs scalar with nothing else changed (the same bits,
# only slower). Checks the library's code: the default clone holds mulpd (SSE2, 2 doubles), the
# AVX2 clone vmulpd on ymm registers (4 doubles), and neither an FMA (which would change the bits).
#   ab3_update_simd_test.sh LIBRARY
set -euo pipefail
lib=${1:?usage: ab3_update_simd_test.sh LIBRARY}
code=$(objdump -d -C --no-show-raw-insn "$lib")
body() {  # the instructions of the function whose name matches $1
  awk -v want="$1" '/^[0-9a-f]+ <.*>:$/ { inside = index($0, want) > 0; next } inside' <<<"$code"
}
status=0
for clone in default avx2; do
  insns=$(body "ab3UpdateRows(fbmr::dem::(anonymous namespace)::Ab3Rows const&, unsigned long, unsigned long) [clone .$clone]")
  if [[ -z $insns ]]; then
    echo "FAIL: $lib has no $clone clone of ab3UpdateRows" >&2; status=1; continue
  fi
  if [[ $clone == default ]]; then packed=$(grep -cE '\smulpd\s' <<<"$insns" || true); else
    packed=$(grep -cE '\svmulpd\s.*%ymm' <<<"$insns" || true); fi
  fma=$(grep -cE '\svfn?m(add|sub)' <<<"$insns" || true)
  echo "$clone clone: $packed packed multiplies, $fma FMAs"
  (( packed >= 20 )) || { echo "FAIL: the $clone clone of ab3UpdateRows is not vectorised" >&2; status=1; }
  (( fma == 0 )) || { echo "FAIL: the $clone clone of ab3UpdateRows contracts to FMA" >&2; status=1; }
done
[[ $status == 0 ]] && echo "ok: both clones of the AB3 update are SIMD, without FMA"
exit $status
