// Voidage from particles by splitting each particle's volume over the cells it overlaps
// (docs/physics.md 7.4, method 2, the recommended analytic fractional split), and the particle-cell
// weights w_ic that go with it.
//
// THE SAME WEIGHTS serve all three couplings of docs/physics.md 5.6: the voidage
// eps_c = 1 - (1/V_c) sum_i w_ic V_i, interpolation of gas quantities to a particle
// q_i = sum_c w_ic q_c, and spreading particle forces back S_p,c V_c = sum_i w_ic F_i. Using one set
// makes sum_c S_p,c V_c = sum_i F_i hold to round-off (hazard 12).
//
// Weights (particle of radius R at centre (r_c, theta_c, z_c)): w = f_z(layer) f_r(annulus) f_theta(sector | annulus).
//   capBelow(s) = fraction of the sphere with (coordinate - centre) < s = (1 + s/R)^2 (2 - s/R) / 4 on |s| <= R.
//   f_z: exact cap fractions between the layer planes.
//   f_r: the circles r = i dr treated as planes at s = i dr - r_c (docs/physics.md 7.4; error O(R/r_b)).
//   f_theta: cap fractions of the signed distance d_j = r_c sin(theta_j - theta_c) from the annulus' own
//     sector planes (the half-planes theta = theta_j through the axis: exact for one plane away from the
//     axis, docs/physics.md 7.4; no atan2, cylindrical_grid.h SectorPlane), for the planes within +-90
//     degrees of the centre. Within R of the axis d_j is stretched to d_j + (R - r_c) (d_j / r_c)^3, so
//     that it reaches +-R where a plane passes to the far side, and mixed with an even split over the
//     annulus' sectors, lambda = (1 - r_c/R)^(3/2) for r_c < R, else 0:
//     f_theta = lambda / N_theta + (1 - lambda) plane fraction. At the axis (r_c = 0) this is the even split
//     docs/physics.md 7.4 asks for, and the angle theta_c (undefined there) drops out continuously (hazard 22).
// Every factor sums to 1 over its index, so sum_c w_ic = 1 (weights are renormalised to remove the
// last round-off); every factor is continuous in the particle position, so the voidage changes
// continuously as a particle crosses a cell boundary (hazard 19): on the paper grid at most
// 1.6e-5 per 1 um of travel, against 0.0119 per crossing for centroid binning.
// Accuracy against a finely sampled sphere (tests/simulate/fluid/voidage_continuity_test.cpp): exact
// at single layer and sector planes and at the wall; 0.3-0.6 % of the particle volume misplaced
// in corners (the product form), 1 % at the 4.4 mm circle (planar circles), at most 3.5 % within
// R of the axis (the stretch and the even-split blend; 0.5 % at 0.9 mm). Conservation does not
// depend on it. Volume beyond the wall, below z = 0 or above the top goes into the boundary cells
// (the doc's renormalisation over cells inside the domain) and is counted in VoidageStats, never
// silently.
//
// VoidageOptions picks the method (fluid.voidage_method): "analytic", the split above straight onto
// the fluid cells (the default), or "voidage_grid", the same split onto a finer grid first, carried
// to the fluid cells by exact overlap volumes (voidage_grid.h: a smoother, about twice the cost).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "simulate/fluid/cylindrical_grid.h"

namespace fbmr {
class Scene;
}

namespace fbmr::fluid {

class VoidageGrid;

enum class VoidageMethod {
  analytic,     // fluid.voidage_method = "analytic": cap split onto the fluid cells
  voidageGrid,  // fluid.voidage_method = "voidage_grid": cap split onto the voidage grid, then overlaps
};

struct VoidageOptions {
  VoidageMethod method = VoidageMethod::analytic;
  double voidageGridRadial_m = 2.2e-3;  // fluid.voidage_grid_radial_m: fine annulus width, divides R
  double voidageGridAxial_m = 4e-3;     // fluid.voidage_grid_axial_m: fine layer height
  std::string origin;                   // prefix of error messages (the scene file), may be empty

  // From fluid.voidage_method, fluid.voidage_grid_radial_m and fluid.voidage_grid_axial_m.
  static VoidageOptions fromScene(const Scene& scene);
};

struct CellWeight {
  std::uint32_t cell = 0;      // flat cell index
  std::uint32_t particle = 0;  // the particle's row (set by VoidageField; 0 from particleCellWeights)
  double weight = 0.0;         // fraction of the particle's volume in that cell, (0, 1]
};

// The weights of one particle (centre x, y, z and radius in m), replacing the contents of `out`.
// Returns the fraction of the sphere (planar estimate) lying outside the grid, put into boundary cells.
double particleCellWeights(const CylindricalGrid& grid, double x_m, double y_m, double z_m, double radius_m,
                           std::vector<CellWeight>& out);

// Fraction of a sphere (planar estimate: caps beyond the planes z = 0, z = height and r = radius)
// outside the cylinder r < domainRadius, 0 < z < domainHeight; at most 1.
double sphereFractionOutside(double domainRadius_m, double domainHeight_m, double x_m, double y_m, double z_m,
                             double radius_m) noexcept;

// Particle centres and radii, one entry per particle (e.g. a DEM ParticleState's arrays).
struct ParticleSpheres {
  std::span<const double> x_m, y_m, z_m, radius_m;
  std::size_t size() const noexcept { return radius_m.size(); }
};

// Scratch of spreadInBlocks (weight_spread.h), kept from call to call (no allocation per step).
// `sums` holds zeros between calls.
struct SpreadScratch {
  std::vector<double> sums;          // [block][cell][component]
  std::vector<double> totals;        // [block][component]: the particle sums of what was spread
  std::vector<std::size_t> touched;  // [block][first, end): the cells each block touched
};

struct VoidageStats {
  double minVoidage = 1.0, meanVoidage = 1.0, maxVoidage = 1.0;  // over all cells
  std::size_t cellsBelowMinimum = 0;                             // cells with eps below the threshold given to stats()
  std::size_t particlesOutsideGrid = 0;                          // particles with volume beyond the wall, plate or top
  double volumeOutsideGrid_m3 = 0.0;                             // that volume, assigned to the boundary cells
};

class VoidageField {
 public:
  // The grid must outlive the field. With VoidageMethod::voidageGrid the fine grid and its overlap
  // table are built here (InputError for a voidage grid that does not fit, see voidage_grid.h).
  explicit VoidageField(const CylindricalGrid& grid, const VoidageOptions& options = {});

  VoidageMethod method() const noexcept { return voidageGrid_ ? VoidageMethod::voidageGrid : VoidageMethod::analytic; }
  // The voidage grid in use, or nullptr for the analytic method.
  const VoidageGrid* voidageGrid() const noexcept { return voidageGrid_.get(); }

  // Recomputes every particle's weights and the per-cell solid volume. Weights are computed in
  // parallel (OpenMP, above c_minParallelSpheres) and summed into cells over fixed blocks of particles
  // (weight_spread.h), so the result does not depend on the thread count.
  void update(const ParticleSpheres& spheres);

  std::size_t particleCount() const noexcept { return offsets_.empty() ? 0 : offsets_.size() - 1; }
  // The volume of particle p as of the last update (m^3).
  double particleVolume_m3(std::size_t particle) const noexcept { return particleVolume_[particle]; }
  std::span<const CellWeight> weights(std::size_t particle) const noexcept {
    return std::span<const CellWeight>(entries_).subspan(offsets_[particle],
                                                         offsets_[particle + 1] - offsets_[particle]);
  }
  // Every particle's weights, particle after particle, and where particle p's begin (p <= count):
  // for loops over the weights of a range of particles without a loop per particle (whose varying
  // trip count costs a mispredicted branch per particle).
  std::span<const CellWeight> allWeights() const noexcept { return entries_; }
  std::size_t firstWeight(std::size_t particle) const noexcept { return offsets_[particle]; }
  // Solid volume sum_i w_ic V_i per cell (m^3), flat cell order.
  std::span<const double> solidVolume_m3() const noexcept { return solid_; }
  // eps_c = 1 - solid_c / V_c (docs/physics.md 7.4); not clipped (it can only exceed 1 by round-off).
  double voidage(std::size_t cell) const noexcept { return 1.0 - solid_[cell] / cellVolume_m3_; }
  std::vector<double> voidages() const;

  // q_i = sum_c w_ic q_c for a per-cell field (docs/physics.md 5.6).
  double interpolate(std::size_t particle, std::span<const double> cellField) const noexcept;

  // Cell voidage extremes and what was put into boundary cells; cells with eps below
  // `flagBelow` are counted (hazard 20 flags eps < 0.3).
  VoidageStats stats(double flagBelow = 0.3) const;

 private:
  const CylindricalGrid* grid_;
  std::shared_ptr<const VoidageGrid> voidageGrid_;  // null: analytic; immutable, shared by copies
  double cellVolume_m3_;
  std::vector<std::size_t> offsets_;
  std::vector<CellWeight> entries_;
  std::vector<double> solid_;
  SpreadScratch solidScratch_;                         // the solid volume's spread (weight_spread.h)
  std::vector<double> outsideFraction_;                // per particle
  std::vector<std::vector<CellWeight>> chunkEntries_;  // per thread, reused across updates
  std::vector<std::size_t> counts_;
  std::vector<double> particleVolume_;  // per particle
  // Per particle row (analytic method): where its sphere last lay wholly inside one cell and the
  // domain, and how far its centre may move from there (squared) with the weights unchanged. A
  // cache that checks itself: it is used only for a sphere of the same radius within that distance,
  // whatever particle the row now holds, so it gives the same bits as recomputing.
  struct WholeCell {
    double x_m = 0.0, y_m = 0.0, z_m = 0.0, radius_m = -1.0, slack2_m2 = -1.0;
    std::uint32_t cell = 0;
  };
  std::vector<WholeCell> wholeCell_;
};

// Below this many particles update() runs on one thread.
inline constexpr std::size_t c_minParallelSpheres = 2048;

}  // namespace fbmr::fluid
