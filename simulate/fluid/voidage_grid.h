// The "voidage grid" of the paper's Table 4 (docs/physics.md 7.1, 7.4 method 3; scene key
// fluid.voidage_method = "voidage_grid"): each particle's volume is first split over a finer
// cylindrical grid with the analytic cap split of voidage.h, then carried to the fluid cells by the
// exact overlap volumes of the fine and the fluid cells.
//
// THE FINE GRID is a CylindricalGrid of its own (docs/physics.md 7.1-7.2): annulus width
// w = fluid.voidage_grid_radial_m (2.2 mm = dr / 2 by default), which must divide the tube radius
// R (N_r,fine = R / w an integer within 1e-6; the width used is R / N_r,fine so both walls coincide),
// 4 (2a + 1) sectors in fine annulus a, layers of height fluid.voidage_grid_axial_m (4 mm) from z = 0,
// as many as cover the fluid grid's height H (the top fine layer may stick out above H).
//
// THE OVERLAP TABLE (computed once): fine cell f and fluid cell c are both boxes in (r, theta, z), so
//   |f n c| = (1/2) (angular overlap) (r_hi^2 - r_lo^2) (z overlap)
// exactly; the angular overlap is an integer count of 1 / (N_theta,f N_theta,c) turns (the same
// common refinement as the grid's radial sub-faces), so coincident sector planes give no slivers, and
// fine planes within 1e-6 of a cell size of a fluid plane are snapped onto it. Each row is divided by
// V_f' = sum_c |f n c|, the part of f inside the fluid domain (equal to the closed form to
// round-off), so every row of fractions sums to 1, and the columns sum to the fluid cell volume
// pi dr^2 dz / 4. Then
//   w_ic = sum_f w_if |f n c| / V_f'
// with w_if the analytic weights on the fine grid; duplicates are merged (each fluid cell listed once,
// in increasing cell order) and the weights renormalised to remove the last round-off, so
// sum_c w_ic = 1 and solid volume is conserved exactly as with the analytic split.
//
// CONTINUITY: the table is row-stochastic, so for any particle move
//   max_c |w_ic' - w_ic| <= (1/2) sum_f |w_if' - w_if|  (the total variation on the fine grid).
// Each cap factor's total variation is at most 3 d / (4 R_p) per plane crossing the sphere (d the
// plane's displacement relative to the centre), the product's at most the sum of its factors', so
// away from the axis (r_c >= R_p; one radial and one axial plane, at most two sector planes moving
// by <= sqrt(2) d) a step d changes a fluid cell voidage by at most
//   (V_p / V_c) (3 d / (4 R_p)) (2 + 2 sqrt 2) = 7.2e-5 per 1 um on the paper grid;
// near the axis the even-split blend adds at most 2 d / R_p and the arc coordinate moves by up to
// sqrt(1 + pi^2 / 4) d: K = 2 + 8/3 + 2 sqrt(1 + pi^2 / 4), 1.25e-4 per 1 um.
// tests/simulate/fluid/voidage_grid_test.cpp holds it to this bound on every path (layers,
// sectors, circles, wall, top, axis), where centroid binning jumps by a whole particle's share.
//
// ACCURACY against a finely sampled sphere: the fine cells are not nested in the fluid cells
// (4 mm layers against 5 mm; 4 (4i + 1) and 4 (4i + 3) fine sectors against 4 (2i + 1)), and within a
// fine cell the volume is spread by volume fraction, wherever the particle sits in it. That smears
// each particle over about one fine cell: 29 % of a particle's volume lies in a different fluid cell
// than the sampled sphere's on average (60 random positions in the bed; worst 72 %; 27 % for a
// particle wholly inside one fluid cell), against 0.27 % (worst 3.1 %) for the
// analytic split. In a random bed of 30,250 particles (0.6-30 mm, solid fraction 0.65) the two fields
// differ by 0.039 rms in the cell voidage, by up to 0.24 in the top bed layer (25-30 mm; part of its
// solid goes into the empty layer above) and by up to 0.16 inside the bed, where the cell-to-cell
// noise of random positions (about 0.09) is averaged over neighbouring cells. The method is a
// smoother, not a more accurate split; conservation and continuity are as good as the analytic's.
//
// COST: about twice the analytic update, for 4.0 fluid cells per particle against 2.0 (a fine split
// over more cells, then the mapping). The table (11,600 fine cells on the paper grid, 2.2 entries
// each, 0.8 MB) is built once.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "simulate/fluid/cylindrical_grid.h"
#include "simulate/fluid/voidage.h"

namespace fbmr::fluid {

// One entry of the fine -> fluid overlap table.
struct FineCellOverlap {
  std::uint32_t fluidCell = 0;  // flat fluid cell index
  double volume_m3 = 0.0;       // |f n c|
  double fraction = 0.0;        // |f n c| / V_f', in (0, 1]
};

// Largest fine grid accepted (cells); a finer one is an InputError naming the two keys.
inline constexpr std::size_t c_maxVoidageGridCells = 4'000'000;

class VoidageGrid {
 public:
  // Throws InputError (naming fluid.voidage_grid_radial_m / fluid.voidage_grid_axial_m, prefixed
  // with `origin` and ": " when it is not empty, e.g. the scene file) for a non-positive size, a
  // radial width that does not divide the fluid grid radius, or a grid over c_maxVoidageGridCells.
  VoidageGrid(const CylindricalGrid& fluidGrid, double radialWidth_m, double axialHeight_m,
              const std::string& origin = "");

  const CylindricalGrid& fineGrid() const noexcept { return fine_; }
  std::size_t fineCellCount() const noexcept { return fine_.cellCount(); }
  std::size_t fluidCellCount() const noexcept { return fluidCells_; }

  // The fluid cells that fine cell `fineCell` (flat fine index) overlaps, in increasing cell order.
  std::span<const FineCellOverlap> overlaps(std::size_t fineCell) const noexcept {
    const std::size_t begin = rowBegin_[fineCell];
    return std::span<const FineCellOverlap>(table_).subspan(begin, rowBegin_[fineCell + 1] - begin);
  }
  // V_f': the part of fine cell `fineCell` inside the fluid domain (m^3), the sum of its row.
  double inDomainVolume_m3(std::size_t fineCell) const noexcept { return inDomain_m3_[fineCell]; }
  std::size_t overlapCount() const noexcept { return table_.size(); }

  // The fluid-cell weights of one particle (centre and radius in m) by way of the fine grid,
  // replacing the contents of `out`; each fluid cell once, in increasing order. Returns the fraction
  // of the sphere (planar estimate) outside the fluid domain, as particleCellWeights does.
  double fluidCellWeights(double x_m, double y_m, double z_m, double radius_m, std::vector<CellWeight>& out) const;

 private:
  void buildTable(const CylindricalGrid& fluidGrid);

  CylindricalGrid fine_;
  std::size_t fluidCells_;
  double fluidRadius_m_, fluidHeight_m_;
  std::vector<std::size_t> rowBegin_;  // fine cell -> first entry in table_ (size fine cells + 1)
  std::vector<FineCellOverlap> table_;
  std::vector<double> inDomain_m3_;  // per fine cell
};

}  // namespace fbmr::fluid
