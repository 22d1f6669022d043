// The Table 4 grid (docs/physics.md 7.1-7.3, 5.4; hazard 22): cell counts and volumes, point location
// including the axis and the wall, the non-conforming annulus interfaces, scene validation.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/errors.h"
#include "common/rng.h"
#include "common/scene.h"
#include "simulate/fluid/cylindrical_grid.h"

namespace fbmr::fluid {
namespace {

constexpr double c_twoPi = 2.0 * 3.14159265358979323846;

CylindricalGrid paperGrid() { return CylindricalGrid::fromScene(Scene::fromString("[fluid]\n", "grid.toml")); }

bool contains(const CellBounds& b, double r, double theta, double z, double tol) {
  return r >= b.rInner_m - tol && r <= b.rOuter_m + tol && theta >= b.thetaBegin_rad - tol &&
         theta <= b.thetaEnd_rad + tol && z >= b.zBottom_m - tol && z <= b.zTop_m + tol;
}

TEST(CylindricalGrid, PaperGridHas100CellsPerLayerAnd2300CellsOf7603Mm3) {
  const CylindricalGrid g = paperGrid();
  EXPECT_EQ(g.annuli(), 5);
  EXPECT_EQ(g.layers(), 23);
  const int expectedSectors[] = {4, 12, 20, 28, 36};
  for (int i = 0; i < 5; ++i) EXPECT_EQ(g.sectors(i), expectedSectors[i]);
  EXPECT_EQ(g.cellsPerLayer(), 100);
  EXPECT_EQ(g.cellCount(), 2300u);
  EXPECT_NEAR(g.cellVolume_m3(), 76.03e-9, 0.005e-9);
  EXPECT_NEAR(g.radius_m(), 0.022, 1e-15);
  EXPECT_NEAR(g.height_m(), 0.115, 1e-15);
  // docs/physics.md 7.2: arc at mid-radius 3.456 mm in every annulus.
  for (int i = 0; i < 5; ++i) EXPECT_NEAR((i + 0.5) * g.annulusWidth_m() * g.sectorAngle_rad(i), 3.456e-3, 0.0005e-3);
}

TEST(CylindricalGrid, EveryCellHasTheSameVolumeAndTheFlatIndexRoundTrips) {
  const CylindricalGrid g = paperGrid();
  double total = 0.0;
  for (std::size_t c = 0; c < g.cellCount(); ++c) {
    const CellIndex idx = g.cellIndex(c);
    ASSERT_EQ(g.flatIndex(idx), c);
    const CellBounds b = g.bounds(idx);
    const double v = 0.5 * (b.thetaEnd_rad - b.thetaBegin_rad) * (b.rOuter_m * b.rOuter_m - b.rInner_m * b.rInner_m) *
                     (b.zTop_m - b.zBottom_m);
    EXPECT_NEAR(v, g.cellVolume_m3(), 1e-12 * g.cellVolume_m3()) << "cell " << c;
    total += v;
  }
  const double cylinder = 0.5 * c_twoPi * 0.022 * 0.022 * 0.115;
  EXPECT_NEAR(total, cylinder, 1e-12 * cylinder);
}

TEST(CylindricalGrid, EveryPointMapsToACellWhoseBoundsContainIt) {
  const CylindricalGrid g = paperGrid();
  for (std::uint64_t n = 0; n < 20000; ++n) {
    const double r = g.radius_m() * std::sqrt(uniform01(7, RngStream::initialPositionX, n));
    const double theta = c_twoPi * uniform01(7, RngStream::initialPositionY, n);
    const double z = g.height_m() * uniform01(7, RngStream::initialPositionZ, n);
    const CellIndex c = g.locateCartesian(r * std::cos(theta), r * std::sin(theta), z);
    ASSERT_TRUE(contains(g.bounds(c), r, theta, z, 1e-12)) << "r " << r << " theta " << theta << " z " << z;
    ASSERT_EQ(g.locate(r, theta, z), c);
    ASSERT_EQ(g.locate(r, theta - c_twoPi, z), c);
  }
}

TEST(CylindricalGrid, AxisPointsGiveAValidCellWithoutNaN) {
  const CylindricalGrid g = paperGrid();
  for (double x : {0.0, -0.0, 1e-13, -1e-13, 5e-324}) {
    const CellIndex c = g.locateCartesian(x, -0.0, 0.0123);
    EXPECT_EQ(c.annulus, 0);
    EXPECT_EQ(c.sector, 0);
    EXPECT_EQ(c.layer, 2);
  }
  // Just off the axis the angle decides: (-1 um, -1 um) is in the third quadrant.
  EXPECT_EQ(g.locateCartesian(-1e-6, -1e-6, 0.0).sector, 2);
  // Angles that round to 2 pi, and negative zero, stay inside [0, N).
  EXPECT_EQ(g.locate(0.02, -1e-17, 0.0).sector, 35);
  const int nearTwoPi = g.locate(0.02, c_twoPi * (1.0 - 1e-16), 0.0).sector;
  EXPECT_TRUE(nearTwoPi == 35 || nearTwoPi == 0) << nearTwoPi;
  EXPECT_EQ(g.locate(0.02, -1e-9, 0.0).sector, 35);
  EXPECT_EQ(g.locate(0.02, c_twoPi, 0.0).sector, 0);
}

TEST(CylindricalGrid, WallPlateAndTopPointsAreClampedIntoTheBoundaryCells) {
  const CylindricalGrid g = paperGrid();
  EXPECT_EQ(g.locate(0.022, 0.1, 0.01).annulus, 4);
  EXPECT_EQ(g.locate(0.0226, 0.1, 0.01).annulus, 4);  // a wall overlap of a particle's surface
  EXPECT_EQ(g.locate(0.0219999, 0.1, 0.01).annulus, 4);
  EXPECT_EQ(g.locate(0.0044, 0.1, 0.01).annulus, 1);
  EXPECT_EQ(g.locate(0.01, 0.1, -1e-4).layer, 0);
  EXPECT_EQ(g.locate(0.01, 0.1, 0.115).layer, 22);
  EXPECT_EQ(g.locate(0.01, 0.1, 0.118).layer, 22);
  EXPECT_EQ(g.locate(std::nan(""), 0.1, std::nan("")), (CellIndex{0, 0, 0}));
}

TEST(CylindricalGrid, InterfaceSubFacesTileBothSidesExactly) {
  const CylindricalGrid g = paperGrid();
  const double dz = g.layerHeight_m();
  for (int i = 0; i + 1 < g.annuli(); ++i) {
    const double rB = (i + 1) * g.annulusWidth_m(), full = c_twoPi * rB * dz;
    const auto faces = g.interfaceFaces(i);
    // gcd(4(2i+1), 4(2i+3)) = 4: four shared boundaries, so N_i + N_{i+1} - 4 sub-faces.
    EXPECT_EQ(static_cast<int>(faces.size()), g.sectors(i) + g.sectors(i + 1) - 4);
    double area = 0.0, sx = 0.0, sy = 0.0;
    for (const RadialSubFace& f : faces) {
      EXPECT_GT(f.thetaEnd_rad, f.thetaBegin_rad);
      // The sub-face lies inside both cells' angular extent.
      const CellBounds in = g.bounds({i, f.innerSector, 0}), out = g.bounds({i + 1, f.outerSector, 0});
      EXPECT_GE(f.thetaBegin_rad, std::max(in.thetaBegin_rad, out.thetaBegin_rad) - 1e-14);
      EXPECT_LE(f.thetaEnd_rad, std::min(in.thetaEnd_rad, out.thetaEnd_rad) + 1e-14);
      EXPECT_NEAR(f.area_m2, rB * (f.thetaEnd_rad - f.thetaBegin_rad) * dz, 1e-15 * full);
      area += f.area_m2;
      sx += f.areaX_m2;
      sy += f.areaY_m2;
    }
    EXPECT_NEAR(area, full, 1e-13 * full) << "interface " << i;
    EXPECT_NEAR(sx, 0.0, 1e-13 * full);
    EXPECT_NEAR(sy, 0.0, 1e-13 * full);
    // Each side sees its whole face: every inner cell r_b dtheta_i dz, every outer cell r_b dtheta_{i+1} dz.
    double innerTotal = 0.0, outerTotal = 0.0;
    for (int j = 0; j < g.sectors(i); ++j) {
      double a = 0.0;
      for (const RadialSubFace& f : g.outerFaces(i, j)) {
        EXPECT_EQ(f.innerSector, j);
        a += f.area_m2;
      }
      EXPECT_NEAR(a, rB * g.sectorAngle_rad(i) * dz, 1e-13 * full);
      innerTotal += a;
    }
    for (int m = 0; m < g.sectors(i + 1); ++m) {
      double a = 0.0;
      for (const RadialSubFace& f : g.innerFaces(i + 1, m)) {
        EXPECT_EQ(f.outerSector, m);
        a += f.area_m2;
      }
      EXPECT_NEAR(a, rB * g.sectorAngle_rad(i + 1) * dz, 1e-13 * full);
      outerTotal += a;
    }
    EXPECT_NEAR(innerTotal, full, 1e-13 * full);
    EXPECT_NEAR(outerTotal, full, 1e-13 * full);
  }
  EXPECT_TRUE(g.innerFaces(0, 0).empty());  // the axis face has zero area
  EXPECT_TRUE(g.outerFaces(4, 0).empty());  // the wall
}

TEST(CylindricalGrid, EveryCellIsClosedTheAreaVectorsOfItsFacesSumToZero) {
  // Geometric conservation (docs/physics.md 5.4, hazard 13): outer and inner sub-faces, the two sector
  // planes S = -+ dr dz (-sin theta_b, cos theta_b), the outer wall; top and bottom cancel in z.
  const CylindricalGrid g = paperGrid();
  const double dr = g.annulusWidth_m(), dz = g.layerHeight_m(), scale = dr * dz;
  for (int i = 0; i < g.annuli(); ++i)
    for (int j = 0; j < g.sectors(i); ++j) {
      const CellBounds b = g.bounds({i, j, 0});
      double sx = dr * dz * (std::sin(b.thetaBegin_rad) - std::sin(b.thetaEnd_rad));
      double sy = dr * dz * (std::cos(b.thetaEnd_rad) - std::cos(b.thetaBegin_rad));
      if (i + 1 < g.annuli()) {
        for (const RadialSubFace& f : g.outerFaces(i, j)) sx += f.areaX_m2, sy += f.areaY_m2;
      } else {
        const double rW = g.radius_m();
        sx += rW * dz * (std::sin(b.thetaEnd_rad) - std::sin(b.thetaBegin_rad));
        sy += rW * dz * (std::cos(b.thetaBegin_rad) - std::cos(b.thetaEnd_rad));
      }
      for (const RadialSubFace& f : g.innerFaces(i, j)) sx -= f.areaX_m2, sy -= f.areaY_m2;
      EXPECT_NEAR(sx, 0.0, 1e-14 * scale) << "annulus " << i << " sector " << j;
      EXPECT_NEAR(sy, 0.0, 1e-14 * scale) << "annulus " << i << " sector " << j;
    }
}

std::string gridError(const std::vector<std::string>& overrides) {
  try {
    (void)CylindricalGrid::fromScene(Scene::fromString("[fluid]\n", "grid.toml", overrides));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CylindricalGrid, SceneValidationNamesTheKeys) {
  const std::string small = gridError({"fluid.annuli=4"});
  EXPECT_NE(small.find("grid.toml: fluid.annulus_width_m"), std::string::npos) << small;
  EXPECT_NE(small.find("does not cover the bed radius"), std::string::npos) << small;
  EXPECT_NE(small.find("bed.diameter_m"), std::string::npos) << small;
  const std::string large = gridError({"fluid.annulus_width_m=0.005"});
  EXPECT_NE(large.find("extends beyond"), std::string::npos) << large;
  EXPECT_EQ(gridError({"fluid.annuli=6", "fluid.annulus_width_m=3.6666667e-3"}), "");
  EXPECT_EQ(gridError({"bed.diameter_m=0.04", "fluid.annulus_width_m=0.004"}), "");
  const CylindricalGrid fine = CylindricalGrid::fromScene(
      Scene::fromString("[fluid]\n", "g", {"fluid.annuli=10", "fluid.annulus_width_m=0.0022"}));
  EXPECT_EQ(fine.cellsPerLayer(), 400);
  EXPECT_THROW(CylindricalGrid(0, 1e-3, 1, 1e-3), InputError);
  EXPECT_THROW(CylindricalGrid(1, -1e-3, 1, 1e-3), InputError);
}

}  // namespace
}  // namespace fbmr::fluid
