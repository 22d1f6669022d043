// Unit tests of common/map_grid.h/.cpp: the shared pixel grid (pixel edges on the axis and the plate).
#include "common/map_grid.h"

#include <gtest/gtest.h>

#include <limits>

#include "common/scene.h"

namespace fbmr {
namespace {

constexpr double c_tol = 1e-15;  // m: pixel centres are a product and a sum, exact to rounding

TEST(MapGrid, DefaultsAreThePapersGrid) {
  const MapGrid g;
  EXPECT_EQ(g.nx, 64);
  EXPECT_EQ(g.nz, 64);
  EXPECT_EQ(g.pixelX_m, 0.94e-3);
  EXPECT_EQ(g.pixelZ_m, 1.04e-3);
  EXPECT_EQ(g.pixelCount(), 4096u);
  EXPECT_NEAR(g.xMin_m(), -0.03008, c_tol);
  EXPECT_EQ(g.zMin_m(), 0.0);
  EXPECT_EQ(g.flatIndex(5, 3), 3u * 64u + 5u);
  EXPECT_EQ(g.describe(), "64 x 64 pixels of 0.94 mm x 1.04 mm");
}

TEST(MapGrid, FromSceneReadsTheMapKeys) {
  const MapGrid d = MapGrid::fromScene(Scene::fromString("", "t.toml"));
  EXPECT_TRUE(d == MapGrid{});
  const MapGrid g = MapGrid::fromScene(Scene::fromString("[map]\nnx = 32\nnz = 16\npixel_x_m = 1e-3\n", "t.toml"));
  EXPECT_EQ(g.nx, 32);
  EXPECT_EQ(g.nz, 16);
  EXPECT_EQ(g.pixelX_m, 1e-3);
  EXPECT_EQ(g.pixelZ_m, 1.04e-3);
  EXPECT_FALSE(g == MapGrid{});
}

TEST(MapGrid, PixelCentres) {
  const MapGrid g;
  EXPECT_NEAR(g.centreX_m(0), -31.5 * 0.94e-3, c_tol);
  EXPECT_NEAR(g.centreX_m(31), -0.47e-3, c_tol);
  EXPECT_NEAR(g.centreX_m(32), 0.47e-3, c_tol);
  EXPECT_NEAR(g.centreX_m(63), 31.5 * 0.94e-3, c_tol);
  EXPECT_NEAR(g.centreZ_m(0), 0.52e-3, c_tol);
  EXPECT_NEAR(g.centreZ_m(63), 63.5 * 1.04e-3, c_tol);
  // Each centre lies in its own pixel.
  for (int n = 0; n < g.nz; ++n)
    for (int m = 0; m < g.nx; ++m)
      ASSERT_EQ(g.pixelOf(g.centreX_m(m), g.centreZ_m(n)), static_cast<std::int64_t>(g.flatIndex(m, n)))
          << "pixel (" << m << ", " << n << ")";
}

TEST(MapGrid, AxisAndPlateAreEdges) {
  const MapGrid g;
  EXPECT_EQ(g.pixelOf(0.0, 0.0), 32) << "x = 0 is the left edge of column nx/2, z = 0 of row 0";
  EXPECT_EQ(g.pixelOf(-1e-12, 0.0), 31) << "just left of the axis: column nx/2 - 1";
  EXPECT_EQ(g.pixelOf(0.0, -1e-12), -1) << "below the distributor";
  EXPECT_EQ(g.pixelOf(0.0, 1.04e-3), 64 + 32) << "z on the edge of row 1 belongs to row 1";
}

TEST(MapGrid, OuterEdges) {
  const MapGrid g;
  const double halfWidth = 0.5 * g.nx * g.pixelX_m;
  EXPECT_EQ(g.pixelOf(-halfWidth, 0.0), 0) << "the left edge is inside (half-open pixels)";
  EXPECT_EQ(g.pixelOf(halfWidth, 0.0), -1) << "the right edge is outside";
  EXPECT_EQ(g.pixelOf(halfWidth - 1e-12, 0.0), 63);
  EXPECT_EQ(g.pixelOf(-halfWidth - 1e-12, 0.0), -1);
  EXPECT_EQ(g.pixelOf(0.0, g.nz * g.pixelZ_m), -1) << "the top edge is outside";
  EXPECT_EQ(g.pixelOf(0.0, g.nz * g.pixelZ_m - 1e-12), 63 * 64 + 32);
}

TEST(MapGrid, NanAndInfinityAreOutside) {
  const MapGrid g;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(g.pixelOf(nan, 0.01), -1);
  EXPECT_EQ(g.pixelOf(0.0, nan), -1);
  EXPECT_EQ(g.pixelOf(inf, 0.01), -1);
  EXPECT_EQ(g.pixelOf(-inf, 0.01), -1);
  EXPECT_EQ(g.pixelOf(0.0, inf), -1);
}

TEST(MapGrid, BedWallColumns) {
  // The wall at |x| = 22 mm: 22 / 0.94 = 23.40 pixels from the axis, so columns 32 - 24 = 8 and
  // 32 + 23 = 55.
  const MapGrid g;
  EXPECT_EQ(g.pixelOf(-0.022, 0.0), 8);
  EXPECT_EQ(g.pixelOf(0.022, 0.0), 55);
  EXPECT_EQ(g.pixelOf(0.022, 0.02), 19 * 64 + 55) << "z = 20 mm: row floor(20 / 1.04) = 19";
}

}  // namespace
}  // namespace fbmr
