// The constant-volume cylindrical fluid grid of the paper's Table 4 (docs/physics.md 7.1-7.3, 5.4).
//
// N_r annuli of width dr; annulus i (0-based here, i + 1 in docs/physics.md) spans [i dr, (i+1) dr]
// and has N_theta,i = 4 (2i + 1) sectors of angle 2 pi / N_theta,i, starting at theta = 0 (the +x
// axis) and running counter-clockwise; N_z layers of height dz from z = 0 (the distributor).
// Every cell has the volume pi dr^2 dz / 4 (docs/physics.md 7.2) and each layer 4 N_r^2 cells.
// Flat cell index: layer * cellsPerLayer + 4 i^2 + sector (annulus i starts at 4 i^2).
//
// Radial faces between annulus i and i + 1 are non-conforming: the face of a cell is split into
// sub-faces, one per overlap of the two angular partitions (docs/physics.md 5.4), computed exactly in
// integer arithmetic on the common refinement, so coincident boundaries give no sliver faces.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace fbmr {
class Scene;
}

namespace fbmr::fluid {

// Points closer to the axis than this (m) get sector 0: atan2 and 1/r are not evaluated (hazard 22).
inline constexpr double c_axisRadius_m = 1e-12;

struct CellIndex {
  int annulus = 0;  // 0 .. N_r - 1
  int sector = 0;   // 0 .. N_theta,annulus - 1
  int layer = 0;    // 0 .. N_z - 1
  bool operator==(const CellIndex&) const = default;
};

// The cell occupies rInner <= r < rOuter, thetaBegin <= theta < thetaEnd, zBottom <= z < zTop.
struct CellBounds {
  double rInner_m, rOuter_m;
  double thetaBegin_rad, thetaEnd_rad;  // within [0, 2 pi]
  double zBottom_m, zTop_m;
};

// One sub-face of the cylinder r = r_b = (i + 1) dr between annulus i and i + 1, per unit layer.
struct RadialSubFace {
  int innerSector = 0;  // sector in annulus i
  int outerSector = 0;  // sector in annulus i + 1
  double thetaBegin_rad = 0.0, thetaEnd_rad = 0.0;
  double arcLength_m = 0.0;  // r_b (thetaEnd - thetaBegin)
  double area_m2 = 0.0;      // arcLength dz
  // Area vector pointing out of the inner cell (docs/physics.md 5.4):
  // S = r_b dz (sin thetaEnd - sin thetaBegin, cos thetaBegin - cos thetaEnd, 0).
  double areaX_m2 = 0.0, areaY_m2 = 0.0;
};

// The plane through the axis at the start of a sector, theta_j = j 2 pi / N_theta: its direction
// (cos theta_j, sin theta_j). For a point (x, y) at radius r and angle theta,
//   x sin theta_j - y cos theta_j = r sin(theta_j - theta)  (signed distance from the plane, > 0 where
//   the plane lies counter-clockwise ahead of the point),
//   x cos theta_j + y sin theta_j = r cos(theta_j - theta).
struct SectorPlane {
  double cos = 1.0, sin = 0.0;
  double distanceAhead(double x_m, double y_m) const noexcept { return x_m * sin - y_m * cos; }
  double alongPlane(double x_m, double y_m) const noexcept { return x_m * cos + y_m * sin; }
};

class CylindricalGrid {
 public:
  // Throws InputError for a non-positive count or size.
  CylindricalGrid(int annuli, double annulusWidth_m, int layers, double layerHeight_m);
  // From fluid.annuli, fluid.annulus_width_m, fluid.layers, fluid.layer_height_m; the annuli must
  // reach the tube wall bed.diameter_m / 2 (the gas wall is the grid's outer face).
  static CylindricalGrid fromScene(const Scene& scene);

  int annuli() const noexcept { return annuli_; }
  int layers() const noexcept { return layers_; }
  double annulusWidth_m() const noexcept { return dr_; }
  double layerHeight_m() const noexcept { return dz_; }
  double inverseAnnulusWidth_m() const noexcept { return invDr_; }  // 1 / dr (1/m)
  double inverseLayerHeight_m() const noexcept { return invDz_; }   // 1 / dz (1/m)
  double radius_m() const noexcept { return annuli_ * dr_; }
  double height_m() const noexcept { return layers_ * dz_; }

  int sectors(int annulus) const noexcept { return 4 * (2 * annulus + 1); }
  double sectorAngle_rad(int annulus) const noexcept;
  // The starting planes of the sectors of an annulus, j = 0 .. N_theta - 1 (sector j lies between
  // planes j and j + 1 mod N_theta).
  std::span<const SectorPlane> sectorPlanes(int annulus) const noexcept { return sectorPlanes_[annulus]; }
  int firstCellOfAnnulus(int annulus) const noexcept { return 4 * annulus * annulus; }
  int cellsPerLayer() const noexcept { return 4 * annuli_ * annuli_; }
  std::size_t cellCount() const noexcept { return static_cast<std::size_t>(cellsPerLayer()) * layers_; }
  // pi dr^2 dz / 4, the same for every cell (docs/physics.md 7.2).
  double cellVolume_m3() const noexcept;

  std::size_t flatIndex(const CellIndex& c) const noexcept {
    return static_cast<std::size_t>(c.layer) * cellsPerLayer() + firstCellOfAnnulus(c.annulus) + c.sector;
  }
  CellIndex cellIndex(std::size_t flat) const noexcept;

  // Cell of a point (docs/physics.md 7.3). theta may be any angle (reduced mod 2 pi). Points with
  // r >= radius are clamped into the outer annulus, z < 0 into layer 0 and z >= height into the top
  // layer (wall and plate overlaps); r < c_axisRadius_m gives sector 0 of annulus 0.
  CellIndex locate(double r_m, double theta_rad, double z_m) const noexcept;
  CellIndex locateCartesian(double x_m, double y_m, double z_m) const noexcept;
  CellBounds bounds(const CellIndex& c) const noexcept;

  // All sub-faces between annulus `innerAnnulus` and innerAnnulus + 1 (0 <= innerAnnulus < N_r - 1),
  // in increasing theta; the same in every layer.
  std::span<const RadialSubFace> interfaceFaces(int innerAnnulus) const noexcept;
  // The sub-faces on the outer side of cell (annulus, sector), annulus < N_r - 1 (else empty).
  std::span<const RadialSubFace> outerFaces(int annulus, int sector) const noexcept;
  // The sub-faces on the inner side of cell (annulus, sector), annulus > 0 (else empty: the axis).
  std::span<const RadialSubFace> innerFaces(int annulus, int sector) const noexcept;

 private:
  struct Range {
    std::size_t begin = 0, end = 0;
  };
  void buildInterfaces();

  int annuli_, layers_;
  double dr_, dz_, invDr_, invDz_;
  std::vector<std::vector<RadialSubFace>> interfaces_;  // [innerAnnulus]
  std::vector<std::vector<SectorPlane>> sectorPlanes_;  // [annulus][sector]
  std::vector<std::vector<Range>> outerRanges_;         // [annulus][sector] into interfaces_[annulus]
  std::vector<std::vector<Range>> innerRanges_;         // [annulus][sector] into interfaces_[annulus - 1]
};

}  // namespace fbmr::fluid
