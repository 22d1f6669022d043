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

std::vector<std::size_t> splitByCost(const std::vector<double>& costPrefix, const std::vector<double>& shares) {
  const std::size_t blocks = costPrefix.empty() ? 0 : costPrefix.size() - 1, parts = shares.size();
  std::vector<std::size_t> first(parts + 1, blocks);
  first[0] = 0;
  const double total = blocks ? costPrefix[blocks] : 0.0;
  double before = 0.0;
  for (std::size_t p = 1; p < parts; ++p) {
    // The block boundary nearest the shares of runs 0 .. p-1 (the first one past would hand
    // every run but the last up to a block too many), never before the previous one.
    before += shares[p - 1];
    const double target = total * before;
    const auto past = std::lower_bound(costPrefix.begin(), costPrefix.end(), target);
    std::size_t at = std::min(blocks, static_cast<std::size_t>(past - costPrefix.begin()));
    if (at > 0 && target - costPrefix[at - 1] < costPrefix[at] - target) --at;
    first[p] = std::max(first[p - 1], at);
  }
  return first;
}

const std::vector<double>& ThreadBalance::shares(std::size_t threads) {
  if (speed_.size() != threads) {
    speed_.assign(threads, 0.0);
    sample_.assign(threads, 0.0);
  }
  bool known = true;
  for (std::size_t t = 0; t < threads; ++t) {
    if (sample_[t] > 0.0)
      speed_[t] = speed_[t] > 0.0 ? (1.0 - c_newestWeight) * speed_[t] + c_newestWeight * sample_[t] : sample_[t];
    sample_[t] = 0.0;
    known = known && speed_[t] > 0.0;
  }
  double sum = 0.0;
  for (std::size_t t = 0; t < threads; ++t) sum += speed_[t];
  shares_.assign(threads, 1.0 / static_cast<double>(threads));
  if (known)
    for (std::size_t t = 0; t < threads; ++t) shares_[t] = speed_[t] / sum;
  return shares_;
}

void ThreadBalance::record(std::size_t t, double cost, double seconds) noexcept {
  if (t < sample_.size() && cost > 0.0 && seconds > 0.0) sample_[t] = cost / seconds;
}

}  // namespace fbmr::dem
