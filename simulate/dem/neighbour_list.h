// Cell lists plus a Verlet half list with a skin.
//
// Pairs (i, j) with i < j and |x_j - x_i| < R_i + R_j + skin are stored in CSR form, each row
// sorted by j, with the row of each pair beside it. The list is rebuilt when the largest
// displacement since the last build exceeds skin / 2. The tangential spring of every pair
// (docs/physics.md 2.4) lives here and is carried across rebuilds by (i, j).
// Building is deterministic and does not depend on the thread count.
#pragma once

#include <cstdint>
#include <vector>

#include "simulate/dem/particle_state.h"

namespace fbmr::dem {

// The particles on a grid of cubic cells over their bounding box, each cell as wide as the
// neighbour range (2 r_max + skin): each particle's cell, numbered z-major (then y, then x), so
// that the order of the cell numbers is the lexicographic order of (z, y, x). The neighbour list
// and the row sort (dem_system.cpp) use the same cells.
struct CellBinning {
  int dims[3] = {1, 1, 1};            // cells along x, y, z
  std::vector<std::uint32_t> cellOf;  // per particle
};
CellBinning binIntoCells(const ParticleState& s, double skin_m);

class NeighbourList {
 public:
  explicit NeighbourList(double skin_m) : skin_m_(skin_m) {}

  bool needsRebuild(const ParticleState& s) const;
  // For a caller that checks the displacements in its own pass over the particles
  // (dem_system.cpp): the positions at the last build (m; empty before the first) and the squared
  // displacement beyond which the list must be rebuilt (m^2).
  const std::vector<double>& builtX() const noexcept { return refX_; }
  const std::vector<double>& builtY() const noexcept { return refY_; }
  const std::vector<double>& builtZ() const noexcept { return refZ_; }
  double rebuildDisplacement2_m2() const noexcept { return 0.25 * skin_m_ * skin_m_; }
  void build(const ParticleState& s);

  std::size_t pairCount() const noexcept { return partner_.size(); }
  std::uint64_t builds() const noexcept { return builds_; }

  // Row i: pairs offset(i) .. offset(i+1)-1, partner j > i.
  const std::vector<std::uint32_t>& offsets() const noexcept { return offset_; }
  const std::vector<std::uint32_t>& partners() const noexcept { return partner_; }
  // The row (particle i) of each pair, so that the pair kernel can run over all pairs in one loop.
  const std::vector<std::uint32_t>& rows() const noexcept { return row_; }

  // Tangential spring displacement of each pair (m); zero while the pair does not touch.
  Vec3Array spring;

  // Pairs as (i, j) with their springs, for checkpoints; restore() after build() puts them back.
  struct SavedPair {
    std::uint32_t i, j;
    double sx, sy, sz;
  };
  std::vector<SavedPair> activeSprings() const;
  void restoreSprings(const std::vector<SavedPair>& saved);

 private:
  std::int64_t findPair(std::uint32_t i, std::uint32_t j) const noexcept;
  // cellStart_ and cellParticles_ (particles by cell, in row order) for these cells.
  void sortIntoCells(const CellBinning& cells);
  void carrySprings(std::size_t n);

  double skin_m_;
  std::uint64_t builds_ = 0;
  std::vector<std::uint32_t> offset_, partner_, row_;
  std::vector<double> refX_, refY_, refZ_;  // positions at the last build
  // cell-list scratch
  std::vector<std::uint32_t> cellStart_, cellParticles_;
  std::vector<std::vector<std::uint32_t>> chunkPartners_;  // per chunk of rows, kept for their capacity
  // The next build's offsets, partners and springs, swapped in at its end: the previous build's
  // arrays, kept for their capacity (a fresh allocation of this size is mapped anew and every page
  // faulted in by one thread).
  std::vector<std::uint32_t> nextOffset_, nextPartner_;
  Vec3Array nextSpring_;
};

}  // namespace fbmr::dem
