// The contact loops: particle pairs (from the neighbour list), added straight into per-particle
// force and torque in blocks of rows that never share a row when run at once, then the
// particle-wall contacts; each particle's sum runs in a fixed order for any thread count
// (contact_forces.cpp). The laws themselves are in contact/ (contact_laws.h lists them).
#pragma once

#include <chrono>
#include <cstdint>
#include <utility>
#include <vector>

#include "simulate/dem/dem_config.h"
#include "simulate/dem/neighbour_list.h"
#include "simulate/dem/pair_kernel.h"
#include "simulate/dem/pair_schedule.h"
#include "simulate/dem/particle_state.h"
#include "simulate/dem/wall_kernel.h"

namespace fbmr::dem {

struct ContactStats {
  std::uint64_t pairContacts = 0;
  std::uint64_t wallContacts = 0;
  std::uint64_t farPairContacts = 0;  // touching pairs added after the block passes (pair_kernel.h)
  double maxOverlapFraction = 0.0;    // largest overlap / smaller diameter
  // Each wall's total force on the particles this step (N; the sum of the chunks in row order).
  Vec wallForce_N[wallCount] = {};
};

// The contact with the largest overlap fraction, for error messages (serial; used on failure).
struct WorstContact {
  std::uint32_t i = 0;
  std::int64_t j = -1;  // partner particle, or -1 - wall for a wall contact
  double overlapFraction = 0.0;
};
WorstContact findWorstContact(const ParticleState& s, const NeighbourList& list, const DemConfig& config);

class ContactForces {
 public:
  explicit ContactForces(const DemConfig& config) : config_(config) {}

  // Computes contact forces and torques on every particle (N, N m) into force / torque, updating the
  // tangential springs (pair springs in `list`, wall springs here) by v_t dt. External forces
  // already in `force` are kept (they are added to, not overwritten).
  ContactStats compute(const ParticleState& s, NeighbourList& list, double dt, Vec3Array& force, Vec3Array& torque);

  // The two halves of compute(), for a caller that does the walls in its own pass over the
  // particles: computePairs adds the pair forces (N) to `force` and n x F_t (N, not yet times the
  // radius) to `torque`, which must hold zeros; wallKernel gives the per-particle wall contacts.
  ContactStats computePairs(const ParticleState& s, NeighbourList& list, double dt, Vec3Array& force,
                            Vec3Array& torque);
  WallKernel wallKernel(const ParticleState& s, double dt);

  // computePairs in parts, for a caller that updates the rows in the same parallel region
  // (DemSystem's AB3 pass): beginPairs (serial) prepares the blocks; every thread of the region
  // calls pairsOfThread (its run of blocks, pair_schedule.h), then may take rowsOfThread() and,
  // after waitForRows(begin, end), read and write those rows' state and forces: every other
  // thread's block that reads or writes them is done. endPairs (serial, after the region) adds
  // the far pairs and gives the stats. Updating rows before endPairs is right only where no pair
  // reaches beyond its block's rows (pairsStayInTheirBlocks: there are then no far pairs).
  // rowCostInPairs: the caller's work per row in the same pass, in list entries, which the split
  // of the blocks between the threads balances along with the pairs (0 for the pairs alone).
  void beginPairs(const ParticleState& s, NeighbourList& list, double dt, Vec3Array& force, Vec3Array& torque,
                  double rowCostInPairs = 0.0);
  void pairsOfThread();
  std::pair<std::size_t, std::size_t> rowsOfThread() const;
  void waitForRows(std::size_t rowBegin, std::size_t rowEnd) const;
  // The first of this thread's rows (rowsOfThread) from which no lower thread's block reaches
  // them (an order for the caller's work: it still waits for every row).
  std::size_t firstRowOnlyThisThreadTouches() const;
  // From each thread of the region when its work of the pass is done (its pairs and, fused, its
  // rows): the time it took sets its share of the next pass (ThreadBalance).
  void threadDone();
  ContactStats endPairs();
  // True if every pair of the list lies within the rows its block may write (cached per build).
  bool pairsStayInTheirBlocks(const ParticleState& s, const NeighbourList& list);

  // Wall time spent in the pair loop and in the walls loop, s.
  double pairSeconds = 0.0, wallSeconds = 0.0;

  // Tangential springs of the wall contacts, [wall][particle] (m); saved in checkpoints. After
  // setting them from outside (a restart) call wallSpringsChanged().
  Vec3Array wallSpring[wallCount];
  void wallSpringsChanged();
  // The rows were reordered (new row k is old row order[k]): the wall springs follow.
  void permuteRows(const std::vector<std::uint32_t>& order);
  void resize(std::size_t n);

 private:
  void walls(const ParticleState& s, double dt, Vec3Array& force, Vec3Array& torque, ContactStats& stats);

  DemConfig config_;
  int monodisperse_ = -1;                   // -1: not yet known for this particle set; radii never change in a run
  std::vector<std::uint8_t> wallTouching_;  // per particle: bit w set while touching wall w
  // Per block of rows: its touching pairs that reach beyond the rows it may write (pair_kernel.h).
  std::vector<std::vector<FarPair>> farPairs_;
  // The pair loop's schedule: per-block touching pairs of the last pass and cost prefix,
  // completion flags, each thread's first block.
  std::vector<std::uint64_t> blockContacts_;
  std::vector<double> blockCostPrefix_;
  BlockFlags blockFlags_;
  std::vector<std::size_t> threadBlocks_;
  std::vector<PairKernelTally> threadTally_;
  // The threads' shares of the cost, and when each thread's work in the current pass began.
  ThreadBalance balance_;
  std::vector<std::chrono::steady_clock::time_point> threadStart_;
  // The current pass (beginPairs .. endPairs).
  struct PairPass {
    std::size_t n = 0, rowsPerBlock = 1, blocks = 0;
    const std::uint32_t* offsets = nullptr;
    Vec3Array *force = nullptr, *torque = nullptr;
  } pass_;
  PairKernelArgs pairArgs_{};
  // pairsStayInTheirBlocks of the list build inBlocksBuild_ with blocks of inBlocksRows_ rows.
  std::uint64_t inBlocksBuild_ = ~std::uint64_t{0};
  std::size_t inBlocksRows_ = 0;
  bool inBlocks_ = false;
};

}  // namespace fbmr::dem
