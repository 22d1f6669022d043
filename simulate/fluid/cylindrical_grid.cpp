#include "simulate/fluid/cylindrical_grid.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "common/constants.h"
#include "common/errors.h"
#include "common/format.h"
#include "common/scene.h"

namespace fbmr::fluid {
namespace {

// Relative mismatch allowed between N_r dr and the tube radius (a typed-in 3.6666667e-3 passes).
constexpr double c_wallMatchTolerance = 1e-6;

// floor(x) as an index clamped to [0, n - 1]; NaN gives 0.
int clampedIndex(double x, int n) noexcept {
  if (!(x >= 0.0)) return 0;
  if (x >= static_cast<double>(n)) return n - 1;
  return std::min(static_cast<int>(x), n - 1);
}

}  // namespace

CylindricalGrid::CylindricalGrid(int annuli, double annulusWidth_m, int layers, double layerHeight_m)
    : annuli_(annuli),
      layers_(layers),
      dr_(annulusWidth_m),
      dz_(layerHeight_m),
      invDr_(1.0 / annulusWidth_m),
      invDz_(1.0 / layerHeight_m) {
  if (annuli < 1 || layers < 1)
    throw InputError("cylindrical grid: " + std::to_string(annuli) + " annuli and " + std::to_string(layers) +
                     " layers: both must be at least 1");
  if (!(annulusWidth_m > 0.0) || !(layerHeight_m > 0.0))
    throw InputError("cylindrical grid: annulus width " + formatNumber(annulusWidth_m) + " m and layer height " +
                     formatNumber(layerHeight_m) + " m: both must be positive");
  buildInterfaces();
  sectorPlanes_.resize(annuli_);
  for (int i = 0; i < annuli_; ++i)
    for (int j = 0; j < sectors(i); ++j) {
      const double theta = j * sectorAngle_rad(i);
      sectorPlanes_[i].push_back({std::cos(theta), std::sin(theta)});
    }
}

CylindricalGrid CylindricalGrid::fromScene(const Scene& scene) {
  const auto annuli = scene.getInt("fluid.annuli");
  const double width = scene.getDouble("fluid.annulus_width_m");
  const double tubeRadius = 0.5 * scene.getDouble("bed.diameter_m");
  const double gridRadius = static_cast<double>(annuli) * width;
  const std::string sizes = "fluid.annuli x fluid.annulus_width_m = " + std::to_string(annuli) + " x " +
                            formatNumber(width) + " m = " + formatNumber(gridRadius) + " m";
  const std::string wall = "the tube wall at bed.diameter_m / 2 = " + formatNumber(tubeRadius) + " m";
  if (gridRadius < tubeRadius * (1.0 - c_wallMatchTolerance))
    throw InputError(scene.where("fluid.annulus_width_m") + ": " + sizes + " does not cover the bed radius, " + wall);
  if (gridRadius > tubeRadius * (1.0 + c_wallMatchTolerance))
    throw InputError(scene.where("fluid.annulus_width_m") + ": " + sizes + " extends beyond " + wall +
                     " (the grid's outer face is the gas wall)");
  return CylindricalGrid(static_cast<int>(annuli), width, static_cast<int>(scene.getInt("fluid.layers")),
                         scene.getDouble("fluid.layer_height_m"));
}

double CylindricalGrid::sectorAngle_rad(int annulus) const noexcept { return 2.0 * c_pi / sectors(annulus); }

double CylindricalGrid::cellVolume_m3() const noexcept { return 0.25 * c_pi * dr_ * dr_ * dz_; }

CellIndex CylindricalGrid::cellIndex(std::size_t flat) const noexcept {
  CellIndex c;
  c.layer = static_cast<int>(flat / cellsPerLayer());
  const int inLayer = static_cast<int>(flat % cellsPerLayer());
  // Annulus i holds in-layer indices [4 i^2, 4 (i+1)^2).
  c.annulus = static_cast<int>(std::sqrt(inLayer / 4.0));
  while (firstCellOfAnnulus(c.annulus) > inLayer) --c.annulus;
  while (c.annulus + 1 < annuli_ && firstCellOfAnnulus(c.annulus + 1) <= inLayer) ++c.annulus;
  c.sector = inLayer - firstCellOfAnnulus(c.annulus);
  return c;
}

CellIndex CylindricalGrid::locate(double r_m, double theta_rad, double z_m) const noexcept {
  CellIndex c;
  c.annulus = clampedIndex(r_m / dr_, annuli_);
  c.layer = clampedIndex(z_m / dz_, layers_);
  if (r_m < c_axisRadius_m) return c;  // on the axis every sector touches: take 0 (hazard 22)
  const double turns = theta_rad / (2.0 * c_pi);
  const double fraction = turns - std::floor(turns);  // in [0, 1], 1 only by rounding
  c.sector = clampedIndex(fraction * sectors(c.annulus), sectors(c.annulus));
  return c;
}

CellIndex CylindricalGrid::locateCartesian(double x_m, double y_m, double z_m) const noexcept {
  const double r = std::hypot(x_m, y_m);
  return locate(r, r < c_axisRadius_m ? 0.0 : std::atan2(y_m, x_m), z_m);
}

CellBounds CylindricalGrid::bounds(const CellIndex& c) const noexcept {
  const double dTheta = sectorAngle_rad(c.annulus);
  return {c.annulus * dr_,         (c.annulus + 1) * dr_, c.sector * dTheta,
          (c.sector + 1) * dTheta, c.layer * dz_,         (c.layer + 1) * dz_};
}

void CylindricalGrid::buildInterfaces() {
  interfaces_.assign(std::max(annuli_ - 1, 0), {});
  outerRanges_.assign(annuli_, {});
  innerRanges_.assign(annuli_, {});
  for (int i = 0; i < annuli_; ++i) {
    outerRanges_[i].assign(sectors(i), {});
    innerRanges_[i].assign(sectors(i), {});
  }
  for (int i = 0; i + 1 < annuli_; ++i) {
    // Boundaries in units of one turn / (nIn nOut): inner j at j nOut, outer m at m nIn.
    const std::int64_t nIn = sectors(i), nOut = sectors(i + 1), full = nIn * nOut;
    const double rB = (i + 1) * dr_, unit = 2.0 * c_pi / static_cast<double>(full);
    std::vector<RadialSubFace>& faces = interfaces_[i];
    std::int64_t pos = 0, j = 0, m = 0;
    while (pos < full) {
      const std::int64_t next = std::min((j + 1) * nOut, (m + 1) * nIn);
      RadialSubFace f;
      f.innerSector = static_cast<int>(j);
      f.outerSector = static_cast<int>(m);
      f.thetaBegin_rad = pos * unit;
      f.thetaEnd_rad = next * unit;
      f.arcLength_m = rB * (next - pos) * unit;
      f.area_m2 = f.arcLength_m * dz_;
      f.areaX_m2 = rB * dz_ * (std::sin(f.thetaEnd_rad) - std::sin(f.thetaBegin_rad));
      f.areaY_m2 = rB * dz_ * (std::cos(f.thetaBegin_rad) - std::cos(f.thetaEnd_rad));
      const std::size_t index = faces.size();
      faces.push_back(f);
      Range& outer = outerRanges_[i][j];
      Range& inner = innerRanges_[i + 1][m];
      if (outer.end == 0) outer.begin = index;
      if (inner.end == 0) inner.begin = index;
      outer.end = inner.end = index + 1;
      if ((j + 1) * nOut == next) ++j;
      if ((m + 1) * nIn == next) ++m;
      pos = next;
    }
  }
}

std::span<const RadialSubFace> CylindricalGrid::interfaceFaces(int innerAnnulus) const noexcept {
  if (innerAnnulus < 0 || innerAnnulus + 1 >= annuli_) return {};
  return interfaces_[innerAnnulus];
}

std::span<const RadialSubFace> CylindricalGrid::outerFaces(int annulus, int sector) const noexcept {
  if (annulus < 0 || annulus + 1 >= annuli_) return {};
  const Range r = outerRanges_[annulus][sector];
  return std::span<const RadialSubFace>(interfaces_[annulus]).subspan(r.begin, r.end - r.begin);
}

std::span<const RadialSubFace> CylindricalGrid::innerFaces(int annulus, int sector) const noexcept {
  if (annulus < 1 || annulus >= annuli_) return {};
  const Range r = innerRanges_[annulus][sector];
  return std::span<const RadialSubFace>(interfaces_[annulus - 1]).subspan(r.begin, r.end - r.begin);
}

}  // namespace fbmr::fluid
