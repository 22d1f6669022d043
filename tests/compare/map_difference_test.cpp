// Unit tests of compare/map_difference.cpp: the paper's eq 11-12 over the comparison region.
#include "compare/map_difference.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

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

}  // namespace
}  // namespace fbmr
