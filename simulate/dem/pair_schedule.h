// The order of the pair blocks' work (contact_forces.cpp). Each thread takes one contiguous run of
// blocks, balanced by cost, and works through its run colour by colour (colour = block mod C). A
// block waits only for the blocks of lower colour within its reach (|b - d| < C) that another
// thread holds, so the threads meet at the two ends of their runs instead of at a barrier after
// every colour. Every row still receives its blocks' sums in colour order: the same bits for any
// thread count. The runs are split by cost (list entries and the last pass's touching pairs), in
// shares that follow each thread's measured speed (ThreadBalance), so that the threads finish
// together; each writes about the same rows step after step. The split decides only which thread
// does a block, never the order of any sum: it may follow the clock.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace fbmr::dem {

// Per block: whether it is done in the current pass (an epoch counter, so no reset per pass).
class BlockFlags {
 public:
  // A new pass over `blocks` blocks: none is done.
  void beginPass(std::size_t blocks);
  void markDone(std::size_t b) noexcept { done_[b].store(epoch_, std::memory_order_release); }
  // Returns once block b is marked done in this pass (what it wrote is then visible).
  void waitDone(std::size_t b) const noexcept;

 private:
  std::unique_ptr<std::atomic<std::uint64_t>[]> done_;
  std::size_t size_ = 0;
  std::uint64_t epoch_ = 0;
};

// Splits blocks 0 .. B-1 into contiguous runs, run p with about shares[p] of the cost (the shares
// sum to 1): costPrefix[b] is the cost of blocks 0 .. b-1 (B + 1 entries, non-decreasing).
// Returns shares.size() + 1 block boundaries, the first 0 and the last B; a run may be empty.
std::vector<std::size_t> splitByCost(const std::vector<double>& costPrefix, const std::vector<double>& shares);

// Each thread's speed in a pass (its cost over the seconds from its start to the end of its work,
// waits for other threads included: the aim is that they end together), smoothed over passes, and
// from it each thread's share of the next pass's cost. A cost model that misses something (the
// caller's work per row, one core slowed by another tenant) is corrected within tens of passes.
class ThreadBalance {
 public:
  // Call once per pass, before the threads work (one thread): the shares for `threads` threads,
  // folding in what record() measured in the pass before. Equal until every thread is measured.
  const std::vector<double>& shares(std::size_t threads);
  // From thread t at the end of its work in the pass: `cost` done in `seconds`.
  void record(std::size_t t, double cost, double seconds) noexcept;

  // Weight of the newest pass in the smoothed speed.
  static constexpr double c_newestWeight = 0.1;

 private:
  std::vector<double> speed_, sample_, shares_;
};

}  // namespace fbmr::dem
