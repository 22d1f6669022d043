#include "simulate/fluid/gas_faces.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fbmr::fluid {
namespace {

// Centroid of the annular sector r1 <= r <= r2, t1 <= theta <= t2 (m):
// r_bar = (2/3) (r2^3 - r1^3) / (r2^2 - r1^2) * sin(h) / h at theta = (t1 + t2) / 2, h = (t2 - t1) / 2.
Vec3d sectorCentroid(double r1, double r2, double t1, double t2, double z) {
  const double h = 0.5 * (t2 - t1);
  const double rBar = (2.0 / 3.0) * (r2 * r2 * r2 - r1 * r1 * r1) / (r2 * r2 - r1 * r1) * std::sin(h) / h;
  const double mid = 0.5 * (t1 + t2);
  return {rBar * std::cos(mid), rBar * std::sin(mid), z};
}

// Centroid of the arc r = rB, t1 <= theta <= t2 (what a curved face's centroid is here).
Vec3d arcCentroid(double rB, double t1, double t2, double z) {
  const double h = 0.5 * (t2 - t1), mid = 0.5 * (t1 + t2);
  const double r = rB * std::sin(h) / h;
  return {r * std::cos(mid), r * std::sin(mid), z};
}

Vec3d difference(const Vec3d& a, const Vec3d& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
double norm(const Vec3d& a) { return std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z); }

}  // namespace

GasFaces::GasFaces(const CylindricalGrid& grid) : grid_(&grid) {
  const int nR = grid.annuli(), nZ = grid.layers(), perLayer = grid.cellsPerLayer();
  const double dr = grid.annulusWidth_m(), dz = grid.layerHeight_m();
  const double cellArea = grid.cellVolume_m3() / dz;  // pi dr^2 / 4, every cell's top and bottom
  centroid_.resize(grid.cellCount());
  annulusOfInLayer_.resize(perLayer);
  for (std::size_t c = 0; c < grid.cellCount(); ++c) {
    const CellIndex ci = grid.cellIndex(c);
    const CellBounds b = grid.bounds(ci);
    centroid_[c] =
        sectorCentroid(b.rInner_m, b.rOuter_m, b.thetaBegin_rad, b.thetaEnd_rad, 0.5 * (b.zBottom_m + b.zTop_m));
    if (ci.layer == 0) annulusOfInLayer_[c] = ci.annulus;
  }
  auto addInterior = [&](std::size_t left, std::size_t right, Vec3d area, FaceKind kind, Vec3d faceCentroid) {
    InteriorFace f;
    f.left = static_cast<std::uint32_t>(left);
    f.right = static_cast<std::uint32_t>(right);
    f.area_m2 = area;
    f.areaMagnitude_m2 = norm(area);
    f.leftToRight_m = difference(centroid_[right], centroid_[left]);
    f.distance_m = norm(f.leftToRight_m);
    f.kind = kind;
    f.centroid_m = faceCentroid;
    interior_.push_back(f);
  };
  for (int k = 0; k < nZ; ++k) {
    for (int i = 0; i < nR; ++i) {
      const int nTheta = grid.sectors(i);
      const double dTheta = grid.sectorAngle_rad(i);
      for (int j = 0; j < nTheta; ++j) {
        const std::size_t c = grid.flatIndex({i, j, k});
        // Azimuthal face at theta_b = (j + 1) dTheta towards sector j + 1: S = dr dz (-sin, cos, 0).
        // Annulus 0 has 4 sectors of 90 degrees; every annulus has at least 4, so j + 1 != j.
        const double thetaB = (j + 1) * dTheta;
        const std::size_t next = grid.flatIndex({i, (j + 1) % nTheta, k});
        const double zMid = (k + 0.5) * dz, rMid = (i + 0.5) * dr;
        addInterior(c, next, {-dr * dz * std::sin(thetaB), dr * dz * std::cos(thetaB), 0.0}, FaceKind::azimuthal,
                    {rMid * std::cos(thetaB), rMid * std::sin(thetaB), zMid});
        // Axial face towards the layer above.
        if (k + 1 < nZ)
          addInterior(c, c + perLayer, {0.0, 0.0, cellArea}, FaceKind::axial,
                      {centroid_[c].x, centroid_[c].y, (k + 1) * dz});
        // Wall: the cylinder r = R between the sector's angles, outward.
        if (i == nR - 1) {
          const double t1 = j * dTheta, t2 = (j + 1) * dTheta, rW = grid.radius_m();
          BoundaryFace w;
          w.cell = static_cast<std::uint32_t>(c);
          w.area_m2 = {rW * dz * (std::sin(t2) - std::sin(t1)), rW * dz * (std::cos(t1) - std::cos(t2)), 0.0};
          w.areaMagnitude_m2 = norm(w.area_m2);
          w.halfThickness_m = rW * std::cos(0.5 * dTheta) - std::hypot(centroid_[c].x, centroid_[c].y);
          w.centroid_m = arcCentroid(rW, t1, t2, zMid);
          wall_.push_back(w);
        }
        const Vec3d& cc = centroid_[c];
        if (k == 0)
          bottom_.push_back(
              {static_cast<std::uint32_t>(c), {0.0, 0.0, -cellArea}, cellArea, 0.5 * dz, {cc.x, cc.y, 0.0}});
        if (k == nZ - 1)
          top_.push_back(
              {static_cast<std::uint32_t>(c), {0.0, 0.0, cellArea}, cellArea, 0.5 * dz, {cc.x, cc.y, nZ * dz}});
      }
      // Radial sub-faces towards annulus i + 1 (non-conforming, split on the common refinement).
      for (const RadialSubFace& f : grid.interfaceFaces(i))
        addInterior(grid.flatIndex({i, f.innerSector, k}), grid.flatIndex({i + 1, f.outerSector, k}),
                    {f.areaX_m2, f.areaY_m2, 0.0}, FaceKind::radial,
                    arcCentroid((i + 1) * dr, f.thetaBegin_rad, f.thetaEnd_rad, (k + 0.5) * dz));
    }
  }
  shortestDistance_m_ = std::numeric_limits<double>::infinity();
  for (const InteriorFace& f : interior_) shortestDistance_m_ = std::min(shortestDistance_m_, f.distance_m);
  if (interior_.empty()) shortestDistance_m_ = std::min(dz, dr);
}

}  // namespace fbmr::fluid
