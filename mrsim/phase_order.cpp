#include "mrsim/phase_order.h"

#include <numeric>
#include <utility>

#include "common/rng.h"

namespace fbmr::mr {

std::vector<int> PhaseEncodeOrder::permutation(std::uint64_t average) const {
  std::vector<int> perm(static_cast<std::size_t>(lines_));
  std::iota(perm.begin(), perm.end(), 0);
  // Fisher-Yates from the top; draw k of average a uses counter a * lines + k.
  const std::uint64_t base = average * static_cast<std::uint64_t>(lines_);
  for (int k = lines_ - 1; k > 0; --k) {
    const auto r = uniformBelow(seed_, RngStream::phaseEncodeOrder, base + static_cast<std::uint64_t>(k),
                                static_cast<std::uint64_t>(k) + 1);
    std::swap(perm[static_cast<std::size_t>(k)], perm[r]);
  }
  return perm;
}

int PhaseEncodeOrder::line(std::uint64_t excitation) const {
  const auto n = static_cast<std::uint64_t>(lines_);
  switch (kind_) {
    case PhaseOrder::sequential:
      return static_cast<int>(excitation % n);
    case PhaseOrder::randomUniform:
      // A counter range far from the permutation draws, so the two kinds never share numbers.
      return static_cast<int>(uniformBelow(seed_, RngStream::phaseEncodeOrder, (1ULL << 62) + excitation, n));
    case PhaseOrder::randomPermutation:
      break;
  }
  return permutation(excitation / n)[static_cast<std::size_t>(excitation % n)];
}

}  // namespace fbmr::mr
