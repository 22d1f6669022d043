// The order of the pair blocks' work (contact_forces.cpp). Each thread takes one contiguous run of
// blocks, balanced by cost, and works through its run colour by colour (colour = block mod C). A
// block waits only for the blocks of lower colour within its reach (|b - d| < C) that another
// thread holds, so the threads meet at the two ends of their runs instead of at a barrier after
// every colour. Every row still receives its blocks' sums in colour order: the same bits for any
// thread count. The runs are split by cost (list entries and the last pass's touching pairs), so
// that the threads finish together; each writes about the same rows step after step.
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

// Splits blocks 0 .. B-1 into `parts` contiguous runs of about equal cost: costPrefix[b] is the
// cost of blocks 0 .. b-1 (B + 1 entries, non-decreasing). Returns parts + 1 block boundaries,
// the first 0 and the last B; a run may be empty.
std::vector<std::size_t> splitByCost(const std::vector<double>& costPrefix, std::size_t parts);

}  // namespace fbmr::dem
