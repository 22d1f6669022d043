// Unit tests of common/rng.h: the counter-based generator keyed by (seed, stream, index).
#include "common/rng.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace fbmr {
namespace {

// Known value of the SplitMix64 finaliser (reference implementation, state 0 after one step).
static_assert(mix64(0) == 0xE220A8397B1DCDAFULL, "SplitMix64 first output for seed 0");
static_assert(randomBits(1, RngStream::packing, 5) == randomBits(1, RngStream::packing, 5));

TEST(Rng, DeterministicForTheSameKey) {
  for (std::uint64_t i = 0; i < 1000; ++i) {
    ASSERT_EQ(randomBits(42, RngStream::initialPositionX, i), randomBits(42, RngStream::initialPositionX, i));
    ASSERT_EQ(uniform01(42, RngStream::packing, i), uniform01(42, RngStream::packing, i));
  }
}

TEST(Rng, Uniform01IsInHalfOpenUnitInterval) {
  double lo = 1.0, hi = 0.0;
  for (std::uint64_t i = 0; i < 200000; ++i) {
    const double u = uniform01(7, RngStream::velocityJitter, i);
    ASSERT_GE(u, 0.0) << "index " << i;
    ASSERT_LT(u, 1.0) << "index " << i;
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  EXPECT_LT(lo, 1e-4);
  EXPECT_GT(hi, 1.0 - 1e-4);
}

TEST(Rng, Uniform01IsRoughlyUniform) {
  const std::size_t n = 1000000;
  std::vector<std::size_t> bins(10, 0);
  double sum = 0.0, sumSq = 0.0;
  for (std::uint64_t i = 0; i < n; ++i) {
    const double u = uniform01(1, RngStream::initialPositionZ, i);
    sum += u;
    sumSq += u * u;
    ++bins[static_cast<std::size_t>(u * 10)];
  }
  const double mean = sum / n, var = sumSq / n - mean * mean;
  const double meanTol = 5.0 * std::sqrt(1.0 / 12.0 / n);  // 5 standard errors
  EXPECT_NEAR(mean, 0.5, meanTol);
  EXPECT_NEAR(var, 1.0 / 12.0, 1e-3);
  const double binTol = 5.0 * std::sqrt(n * 0.1 * 0.9);
  for (std::size_t b = 0; b < bins.size(); ++b)
    EXPECT_NEAR(static_cast<double>(bins[b]), 0.1 * n, binTol) << "decile " << b;
}

TEST(Rng, DifferentStreamsSeedsAndIndicesDiffer) {
  std::size_t sameStream = 0, sameSeed = 0;
  for (std::uint64_t i = 0; i < 10000; ++i) {
    sameStream += randomBits(1, RngStream::initialPositionX, i) == randomBits(1, RngStream::initialPositionY, i);
    sameSeed += randomBits(1, RngStream::packing, i) == randomBits(2, RngStream::packing, i);
  }
  EXPECT_EQ(sameStream, 0u);
  EXPECT_EQ(sameSeed, 0u);
  // Neighbouring streams are uncorrelated: the correlation of 100k pairs is within 5 sigma of 0.
  const std::size_t n = 100000;
  double sxy = 0, sx = 0, sy = 0, sxx = 0, syy = 0;
  for (std::uint64_t i = 0; i < n; ++i) {
    const double x = uniform01(3, RngStream::initialPositionX, i), y = uniform01(3, RngStream::initialPositionY, i);
    sx += x;
    sy += y;
    sxy += x * y;
    sxx += x * x;
    syy += y * y;
  }
  const double cov = sxy / n - sx / n * sy / n;
  const double corr = cov / std::sqrt((sxx / n - sx * sx / n / n) * (syy / n - sy * sy / n / n));
  EXPECT_NEAR(corr, 0.0, 5.0 / std::sqrt(static_cast<double>(n)));
}

TEST(Rng, UniformBelowStaysInRangeAndCoversIt) {
  std::vector<std::size_t> counts(7, 0);
  const std::size_t n = 70000;
  for (std::uint64_t i = 0; i < n; ++i) {
    const std::uint64_t k = uniformBelow(5, RngStream::phaseEncodeOrder, i, 7);
    ASSERT_LT(k, 7u);
    ++counts[k];
  }
  for (std::size_t k = 0; k < counts.size(); ++k)
    EXPECT_NEAR(static_cast<double>(counts[k]), n / 7.0, 5.0 * std::sqrt(n / 7.0)) << "value " << k;
  EXPECT_EQ(uniformBelow(5, RngStream::phaseEncodeOrder, 3, 1), 0u);
}

}  // namespace
}  // namespace fbmr
