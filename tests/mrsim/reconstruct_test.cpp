#include "mrsim/reconstruct.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mr_test_support.h"
#include "mrsim/slice.h"

namespace fbmr::mr {

TEST(Reconstruct, T2StarWeightsFollowEq9) {
  EXPECT_DOUBLE_EQ(t2starWeight(32, 32, 1e-5, 0.6e-3), 1.0);
  EXPECT_NEAR(t2starWeight(0, 32, 1e-5, 0.6e-3), std::exp(-32 * 1e-5 / 0.6e-3), 1e-15);
  EXPECT_NEAR(t2starWeight(63, 32, 1e-5, 0.6e-3), std::exp(-31 * 1e-5 / 0.6e-3), 1e-15);
  EXPECT_DOUBLE_EQ(t2starWeight(31, 32, 1e-5, 0.6e-3), t2starWeight(33, 32, 1e-5, 0.6e-3));
}

TEST(Reconstruct, SlopeIsLeastSquares) {
  const double x[3] = {-0.045, 0.0, 0.045};
  const double y[3] = {-0.9, 0.05, 1.1};
  // Three symmetric points: slope = (y2 - y0) / (x2 - x0), whatever the middle value.
  EXPECT_NEAR(leastSquaresSlope(x, y, 3), 2.0 / 0.09, 1e-12);
  const double xs[4] = {1, 2, 3, 4}, ys[4] = {2, 4.5, 5.5, 8};
  EXPECT_NEAR(leastSquaresSlope(xs, ys, 4), 1.9, 1e-12);
  const double same[2] = {1, 1};
  EXPECT_EQ(leastSquaresSlope(same, ys, 2), 0.0);
}

TEST(Reconstruct, VelocityFromSlopeIsEq10) {
  // psi at G_max = gamma v G Delta delta 2 / pi  =>  v back.
  const double g = 2.675e8, G = 0.045, D = 2e-3, d = 0.56e-3, v = 0.123;
  const double slope = g * v * D * d * 2 / M_PI;  // psi / G
  EXPECT_NEAR(velocityFromSlope(slope, g, D, d), v, 1e-15);
  EXPECT_NEAR(velocityFromSlope(slope * G / G, g, D, d), v, 1e-15);
}

TEST(Reconstruct, PhaseDifferenceIsWrapSafe) {
  const auto e = [](double a) { return std::polar(2.0, a); };
  EXPECT_NEAR(wrappedPhaseDifference(e(3.0), e(-3.0)), 6.0 - 2 * M_PI, 1e-14);
  EXPECT_NEAR(wrappedPhaseDifference(e(-3.0), e(3.0)), 2 * M_PI - 6.0, 1e-14);
  EXPECT_NEAR(wrappedPhaseDifference(e(0.4), e(0.1)), 0.3, 1e-14);
  EXPECT_NEAR(wrappedPhaseDifference(e(100.3), e(100.0)), 0.3, 1e-12);
}

namespace {
// Index of the largest-magnitude pixel.
std::size_t peak(const std::vector<double>& magnitude) {
  return static_cast<std::size_t>(std::max_element(magnitude.begin(), magnitude.end()) - magnitude.begin());
}
}  // namespace

// One particle at a known (x, z) puts the magnitude peak in its pixel (FFT sign and shifts).
TEST(Reconstruct, OneParticlePeaksInItsPixel) {
  const SequenceParams p = SequenceParams::fromScene(test::scene());
  Reconstructor rec(p);
  const double points[][2] = {
      {0.0071, 0.0213}, {-0.0203, 0.0031}, {0.00047, 0.0005}, {-0.00047, 0.0652}, {0.0295, 0.0406}};
  for (const auto& pt : points) {
    Acquisition acq(p, "test");
    test::feedAll(acq, p, 1, [&](std::size_t, double) { return test::Motion3{pt[0], 0.0, pt[1], 0, 0, 0}; });
    const Reconstruction r = rec.run(acq.kspace(), acq.stats());
    const auto expected = p.grid.pixelOf(pt[0], pt[1]);
    ASSERT_GE(expected, 0);
    EXPECT_EQ(peak(r.magnitude), static_cast<std::size_t>(expected))
        << "particle at x = " << pt[0] << ", z = " << pt[1];
  }
}

TEST(Reconstruct, ParticleAtAPixelCentreHasUnitNormalisedMagnitude) {
  const SequenceParams p = SequenceParams::fromScene(test::scene({"mr.t2star=false", "mr.slice=tophat"}));
  Reconstructor rec(p);
  Acquisition acq(p, "test");
  const double x = p.grid.centreX_m(40), z = p.grid.centreZ_m(20);
  test::feedAll(acq, p, 1, [&](std::size_t, double) { return test::Motion3{x, 0.0, z, 0, 0, 0}; });
  const Reconstruction rr = rec.run(acq.kspace(), acq.stats());
  const std::size_t at = p.grid.flatIndex(40, 20);
  EXPECT_NEAR(rr.magnitude[at] / signalDensity(0.6e-3), 1.0, 1e-9);  // the helper's radius
  // Every other pixel is (numerically) empty: the shifts put the centre exactly on the grid.
  double others = 0.0;
  for (std::size_t i = 0; i < rr.magnitude.size(); ++i)
    if (i != at) others = std::max(others, rr.magnitude[i]);
  EXPECT_LT(others / rr.magnitude[at], 1e-9);
}

// Upward motion reads positive, downward negative, with the value of eq 10.
TEST(Reconstruct, UpwardMotionReadsPositive) {
  const SequenceParams p = SequenceParams::fromScene(test::scene());
  Reconstructor rec(p);
  for (double v : {0.1, -0.2}) {
    Acquisition acq(p, "test");
    const double x = p.grid.centreX_m(30), z0 = p.grid.centreZ_m(25) - v * 1.5e-3;  // mid-window at the centre
    test::feedAll(acq, p, 1, [&](std::size_t, double t) { return test::Motion3{x, 0.0, z0 + v * t, 0, 0, v}; });
    const Reconstruction r = rec.run(acq.kspace(), acq.stats());
    const std::size_t at = p.grid.flatIndex(30, 25);
    EXPECT_NEAR(r.velocity_m_s[at], v, 1e-3 * std::abs(v)) << "v = " << v;
    EXPECT_EQ(r.nearLimitPixels, 0);
    EXPECT_EQ(r.aliasedPixels, 0);
  }
}

TEST(Reconstruct, MaskLeavesEmptyPixelsUndefined) {
  const SequenceParams p = SequenceParams::fromScene(test::scene());
  Reconstructor rec(p);
  Acquisition acq(p, "test");
  test::feedAll(acq, p, 1, [&](std::size_t, double) { return test::Motion3{0.0047, 0.0, 0.0213, 0, 0, 0}; });
  const Reconstruction r = rec.run(acq.kspace(), acq.stats());
  EXPECT_GE(r.definedPixels, 1);
  EXPECT_LT(r.definedPixels, 20) << "one particle defines only the pixels around it";
  EXPECT_TRUE(std::isnan(r.velocity_m_s[p.grid.flatIndex(0, 63)]));
}

TEST(Reconstruct, FastParticleIsReportedAsAliased) {
  const SequenceParams p = SequenceParams::fromScene(test::scene());
  Reconstructor rec(p);
  Acquisition acq(p, "test");
  const double v = 0.5;  // above the 0.366 m/s encoding limit
  const double x = p.grid.centreX_m(30), z0 = p.grid.centreZ_m(25) - v * 1.5e-3;
  test::feedAll(acq, p, 1, [&](std::size_t, double t) { return test::Motion3{x, 0.0, z0 + v * t, 0, 0, v}; });
  const Reconstruction r = rec.run(acq.kspace(), acq.stats());
  EXPECT_GT(r.aliasedPixels, 0);
  const std::size_t at = p.grid.flatIndex(30, 25);
  EXPECT_NEAR(r.velocity_m_s[at], v - 2 * p.encodingLimit_m_s(), 2e-3) << "the phase wraps by 2 pi";
}

}  // namespace fbmr::mr
