#!/usr/bin/env bash
# The pair kernel's instruction-set clones (simulate/dem/pair_kernel.cpp) must hold the kernel
# itself: a contact-law lambda left out of line is compiled for the default target (SSE2) and the
# AVX2 clone then only calls it. Checks the library's symbols: an AVX2 clone of each entry point,
# and no out-of-line lambda of either.
#   pair_kernel_clones_test.sh LIBRARY
set -euo pipefail
lib=${1:?usage: pair_kernel_clones_test.sh LIBRARY}
symbols=$(nm -C "$lib")
status=0
for entry in pairLoopMono pairLoopAnySize; do
  if ! grep -q "$entry(.*\[clone \.avx2\]" <<<"$symbols"; then
    echo "FAIL: $lib has no AVX2 clone of $entry" >&2; status=1
  fi
  if grep -q "$entry(.*{lambda" <<<"$symbols"; then
    echo "FAIL: $lib holds $entry's contact-law lambda out of line (compiled for the default target):" >&2
    grep "$entry(.*{lambda" <<<"$symbols" | head -3 >&2
    status=1
  fi
done
[[ $status == 0 ]] && echo "ok: both pair-kernel entry points have an AVX2 clone holding the kernel"
exit $status
