#include "simulate/dem/pair_schedule.h"

#include <algorithm>
#include <thread>

namespace fbmr::dem {

void BlockFlags::beginPass(std::size_t blocks) {
  if (blocks > size_) {
    done_ = std::make_unique<std::atomic<std::uint64_t>[]>(blocks);
    for (std::size_t b = 0; b < blocks; ++b) done_[b].store(0, std::memory_order_relaxed);
    size_ = blocks;
    epoch_ = 0;
  }
  ++epoch_;
}

void BlockFlags::waitDone(std::size_t b) const noexcept {
  // Spin briefly (the other thread is usually a block away), then yield: on a machine with more
  // runnable threads than cores the thread being waited for may need this core.
  for (unsigned spins = 0; done_[b].load(std::memory_order_acquire) != epoch_; ++spins)
    if (spins >= 256) std::this_thread::yield();
}

std::vector<std::size_t> splitByCost(const std::vector<double>& costPrefix, std::size_t parts) {
  const std::size_t blocks = costPrefix.empty() ? 0 : costPrefix.size() - 1;
  std::vector<std::size_t> first(parts + 1, blocks);
  first[0] = 0;
  const double total = blocks ? costPrefix[blocks] : 0.0;
  for (std::size_t p = 1; p < parts; ++p) {
    // The first block boundary at or past p/parts of the cost, but never before the previous one.
    const double target = total * static_cast<double>(p) / static_cast<double>(parts);
    const auto at = std::lower_bound(costPrefix.begin(), costPrefix.end(), target);
    first[p] = std::max(first[p - 1], std::min(blocks, static_cast<std::size_t>(at - costPrefix.begin())));
  }
  return first;
}

}  // namespace fbmr::dem
