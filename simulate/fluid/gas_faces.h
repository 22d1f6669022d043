// The finite-volume geometry of the gas solver on the constant-volume cylindrical grid
// (docs/physics.md 5.4): cell centroids and every face of every cell with its exact area vector, so
// that each cell's area vectors sum to zero (geometric conservation, hazard 13).
//
// Faces are listed once each. An interior face joins cell `left` to cell `right` and its area
// vector points from left to right. The three boundaries are listed apart:
//   wall   - the cylinder r = R of each outer-annulus cell, area vector outward (full slip, 8.3);
//   bottom - the distributor z = 0 of each layer-0 cell (the inlet, 8.2), area vector -A e_z;
//   top    - the outlet z = H of each top-layer cell (the characteristic outlet, 8.1), +A e_z.
// The face at r = 0 has zero area and is not listed.
#pragma once

#include <cstdint>
#include <vector>

#include "simulate/fluid/cylindrical_grid.h"

namespace fbmr::fluid {

struct Vec3d {
  double x = 0.0, y = 0.0, z = 0.0;
};

enum class FaceKind : std::uint8_t { axial, azimuthal, radial };

struct InteriorFace {
  std::uint32_t left = 0, right = 0;  // flat cell indices
  Vec3d area_m2;                      // area vector, left -> right
  double areaMagnitude_m2 = 0.0;
  Vec3d leftToRight_m;      // centroid(right) - centroid(left)
  double distance_m = 0.0;  // |leftToRight|
  Vec3d centroid_m;         // of the face (for curved faces: of the arc at its radius)
  FaceKind kind = FaceKind::axial;
};

struct BoundaryFace {
  std::uint32_t cell = 0;
  Vec3d area_m2;  // outward
  double areaMagnitude_m2 = 0.0;
  double halfThickness_m = 0.0;  // distance from the cell centroid to the face along its normal
  Vec3d centroid_m;
};

class GasFaces {
 public:
  explicit GasFaces(const CylindricalGrid& grid);

  const CylindricalGrid& grid() const noexcept { return *grid_; }
  std::size_t cellCount() const noexcept { return centroid_.size(); }
  const std::vector<Vec3d>& centroids() const noexcept { return centroid_; }
  const std::vector<InteriorFace>& interior() const noexcept { return interior_; }
  const std::vector<BoundaryFace>& wall() const noexcept { return wall_; }
  const std::vector<BoundaryFace>& bottom() const noexcept { return bottom_; }
  const std::vector<BoundaryFace>& top() const noexcept { return top_; }
  // The shortest centroid-to-centroid distance (m): the acoustic time-step length (hazard 16).
  double shortestDistance_m() const noexcept { return shortestDistance_m_; }
  // The in-layer index (0 .. cellsPerLayer - 1) of a flat cell index, and its annulus.
  int annulusOfCell(std::size_t cell) const noexcept { return annulusOfInLayer_[cell % grid_->cellsPerLayer()]; }

 private:
  const CylindricalGrid* grid_;
  std::vector<Vec3d> centroid_;
  std::vector<InteriorFace> interior_;
  std::vector<BoundaryFace> wall_, bottom_, top_;
  std::vector<int> annulusOfInLayer_;
  double shortestDistance_m_ = 0.0;
};

}  // namespace fbmr::fluid
