// Unit tests of compare/map_difference.cpp: the paper's eq 11-12 over one pixel set, and frame 2's
// never-occupied voxels read as eq 1's zero.
#include "compare/map_difference.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace fbmr {
namespace {

constexpr double c_radius_m = 0.022, c_zmax_m = 0.04;

std::size_t count(const std::vector<bool>& region) {
  std::size_t n = 0;
  for (bool b : region) n += b;
  return n;
}

TEST(ComparisonRegion, DefaultGridBedAnd40mm) {
  // |x_m| = |m - 31.5| * 0.94 mm < 22 mm  ->  m = 9..54 (46 columns);
  // z_n = (n + 0.5) * 1.04 mm <= 40 mm     ->  n = 0..37 (38 rows).
  const MapGrid g;
  const auto region = comparisonRegion(g, c_radius_m, c_zmax_m);
  ASSERT_EQ(region.size(), g.pixelCount());
  EXPECT_EQ(count(region), 46u * 38u);
  EXPECT_EQ(count(region), 1748u);
  EXPECT_TRUE(region[g.flatIndex(9, 0)]);
  EXPECT_FALSE(region[g.flatIndex(8, 0)]);
  EXPECT_TRUE(region[g.flatIndex(54, 37)]);
  EXPECT_FALSE(region[g.flatIndex(55, 37)]);
  EXPECT_FALSE(region[g.flatIndex(54, 38)]);
  for (int n = 0; n < g.nz; ++n) {
    std::size_t inRow = 0;
    for (int m = 0; m < g.nx; ++m) inRow += region[g.flatIndex(m, n)];
    EXPECT_EQ(inRow, n <= 37 ? 46u : 0u) << "row " << n;
  }
}

TEST(ComparisonRegion, ZmaxIsInclusiveOfAPixelCentre) {
  const MapGrid g;
  EXPECT_EQ(count(comparisonRegion(g, c_radius_m, g.centreZ_m(0))), 46u) << "one row whose centre is at zmax";
  EXPECT_EQ(count(comparisonRegion(g, c_radius_m, 0.0)), 0u);
  EXPECT_EQ(count(comparisonRegion(g, 1.0, 1.0)), g.pixelCount());
}

TEST(SquaredDifference, UniformMaps) {
  const MapGrid g;
  const auto region = comparisonRegion(g, c_radius_m, c_zmax_m);
  const std::vector<double> a(g.pixelCount(), 0.1), b(g.pixelCount(), 0.3);
  const SquaredDifference d = squaredDifference(a, b, region);
  EXPECT_EQ(d.pixels, 1748u);
  // (0.1 - 0.3)^2 = 0.04 up to the rounding of 0.1 and 0.3 in binary and of a sum of 1748 terms.
  EXPECT_NEAR(d.meanSquare_m2_s2, 0.04, 1e-14);
  // With binary-exact values the answer is exact: (0.125 - 0.375)^2 = 0.0625.
  const std::vector<double> c(g.pixelCount(), 0.125), e(g.pixelCount(), 0.375);
  EXPECT_EQ(squaredDifference(c, e, region).meanSquare_m2_s2, 0.0625);
  EXPECT_EQ(squaredDifference(a, a, region).meanSquare_m2_s2, 0.0);
}

TEST(SquaredDifference, OnlyTheRegionCounts) {
  const MapGrid g;
  const auto region = comparisonRegion(g, c_radius_m, c_zmax_m);
  std::vector<double> v(g.pixelCount(), 0.0), ref(g.pixelCount(), 0.0);
  v[g.flatIndex(0, 0)] = 100.0;    // outside the bed
  v[g.flatIndex(32, 50)] = 100.0;  // above zmax
  v[g.flatIndex(32, 10)] = 0.5;    // inside: one pixel of 1748 differs by 0.5
  const SquaredDifference d = squaredDifference(v, ref, region);
  EXPECT_EQ(d.pixels, 1748u);
  EXPECT_NEAR(d.meanSquare_m2_s2, 0.25 / 1748.0, 1e-18);
}

TEST(SquaredDifference, NanPixelsAreExcludedFromN) {
  const MapGrid g;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto region = comparisonRegion(g, c_radius_m, c_zmax_m);
  std::vector<double> v(g.pixelCount(), 0.2), ref(g.pixelCount(), 0.0);
  v[g.flatIndex(20, 5)] = nan;
  v[g.flatIndex(21, 5)] = nan;
  ref[g.flatIndex(30, 30)] = nan;
  ref[g.flatIndex(20, 5)] = nan;  // both undefined: still one pixel
  ref[g.flatIndex(0, 0)] = nan;   // outside the region: no effect
  const SquaredDifference d = squaredDifference(v, ref, region);
  EXPECT_EQ(d.pixels, 1748u - 3u);
  EXPECT_NEAR(d.meanSquare_m2_s2, 0.04, 1e-14) << "NaN pixels neither add to the sum nor to N";
}

TEST(SquaredDifference, EmptyOverlapHasNoPixels) {
  const MapGrid g;
  const auto region = comparisonRegion(g, c_radius_m, c_zmax_m);
  const std::vector<double> v(g.pixelCount(), std::numeric_limits<double>::quiet_NaN()), ref(g.pixelCount(), 0.1);
  const SquaredDifference d = squaredDifference(v, ref, region);
  EXPECT_EQ(d.pixels, 0u);
  EXPECT_TRUE(std::isnan(d.meanSquare_m2_s2)) << "no pixels: undefined, not 0; got " << d.meanSquare_m2_s2;
  const SquaredDifference none = squaredDifference(ref, ref, std::vector<bool>(g.pixelCount(), false));
  EXPECT_EQ(none.pixels, 0u);
}

// A 4 x 3 grid of 1 mm pixels: centres x = -1.5, -0.5, 0.5, 1.5 mm, z = 0.5, 1.5, 2.5 mm. With a bed
// radius of 1.6 mm and zmax = 2 mm the region is rows 0 and 1: 8 pixels.
MapGrid smallGrid() {
  MapGrid g;
  g.nx = 4;
  g.nz = 3;
  g.pixelX_m = g.pixelZ_m = 1e-3;
  return g;
}

VelocityMap uniformMap(const std::string& method, double v_m_s) {
  const MapGrid g = smallGrid();
  VelocityMap map;
  map.method = method;
  map.grid = g;
  map.velocity_m_s.assign(g.pixelCount(), v_m_s);
  map.weight.assign(g.pixelCount(), 3.0);
  return map;
}

TEST(ComparedVelocity, Frame2NeverOccupiedIsZeroOthersStayUndefined) {
  const MapGrid g = smallGrid();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const std::string method : {"frame2", "frame1", "particle_tophat"}) {
    VelocityMap map = uniformMap(method, 0.125);
    map.velocity_m_s[g.flatIndex(2, 1)] = nan;  // no frame held a particle of the slice here
    map.weight[g.flatIndex(2, 1)] = 0.0;
    const auto v = comparedVelocity(map);
    if (method == "frame2")
      EXPECT_EQ(v[g.flatIndex(2, 1)], 0.0) << "eq 1: zero in each of the N_frames frames";
    else
      EXPECT_TRUE(std::isnan(v[g.flatIndex(2, 1)])) << method << ": no data, not zero";
    EXPECT_EQ(v[g.flatIndex(1, 1)], 0.125) << method << ": an occupied voxel as written";
  }
}

TEST(CommonPixels, EveryMapAndTheReferenceMustBeDefined) {
  const MapGrid g = smallGrid();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto region = comparisonRegion(g, 1.6e-3, 2e-3);
  EXPECT_EQ(count(region), 8u);
  std::vector<double> ref(g.pixelCount(), 0.0), a(g.pixelCount(), 0.5), b(g.pixelCount(), 0.25);
  ref[g.flatIndex(0, 0)] = nan;
  b[g.flatIndex(3, 1)] = nan;
  a[g.flatIndex(1, 2)] = nan;  // above zmax: outside the region anyway
  const auto pixels = commonPixels(region, {ref, a, b});
  EXPECT_EQ(count(pixels), 6u);
  EXPECT_FALSE(pixels[g.flatIndex(0, 0)]);
  EXPECT_FALSE(pixels[g.flatIndex(3, 1)]);
  EXPECT_TRUE(pixels[g.flatIndex(2, 1)]);
  EXPECT_EQ(commonPixels(region, {}), region);
}

TEST(CommonPixels, OneNForEveryRowOfATable) {
  // The reference 0 (undefined at (0,0)), particle_gaussian 0.5 everywhere, particle_tophat 0.25
  // (undefined at (3,1)), frame2 0.125 where occupied and never occupied at (2,1) and (3,1).
  // Set: 8 - 2 = 6 pixels. By hand: 0.5^2 = 0.25; 0.25^2 = 0.0625; frame2 5 x 0.125^2 / 6 (its
  // never-occupied pixel (2,1) counts as 0 against 0).
  const MapGrid g = smallGrid();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  VelocityMap ref = uniformMap("mr_type", 0.0), gauss = uniformMap("particle_gaussian", 0.5),
              tophat = uniformMap("particle_tophat", 0.25), frame2 = uniformMap("frame2", 0.125);
  ref.velocity_m_s[g.flatIndex(0, 0)] = nan;
  tophat.velocity_m_s[g.flatIndex(3, 1)] = nan;
  for (int m : {2, 3}) {
    frame2.velocity_m_s[g.flatIndex(m, 1)] = nan;
    frame2.weight[g.flatIndex(m, 1)] = 0.0;
  }
  std::vector<std::vector<double>> maps;
  for (const auto* m : {&ref, &gauss, &tophat, &frame2}) maps.push_back(comparedVelocity(*m));
  const auto pixels = commonPixels(comparisonRegion(g, 1.6e-3, 2e-3), maps);
  const double expected[] = {0.25, 0.0625, 5.0 * 0.015625 / 6.0};
  for (std::size_t k = 1; k < maps.size(); ++k) {
    const SquaredDifference d = squaredDifference(maps[k], maps[0], pixels);
    EXPECT_EQ(d.pixels, 6u) << "row " << k;
    EXPECT_DOUBLE_EQ(d.meanSquare_m2_s2, expected[k - 1]) << "row " << k;
  }
}

}  // namespace
}  // namespace fbmr
