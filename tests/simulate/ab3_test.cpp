// The shared AB3 step (simulate/ab3.h, docs/physics.md 6.1) against the exact integral of
// polynomial right-hand sides: Euler is exact for a constant f, AB2 for a linear f(t), AB3 for a
// quadratic f(t) (its history sampled at t_n, t_n - h, t_n - 2h).
#include <gtest/gtest.h>

#include <cmath>

#include "simulate/ab3.h"

namespace fbmr {
namespace {

// The exact integral of f(t) = a + b t + c t^2 over [t0, t0 + h].
double integral(double a, double b, double c, double t0, double h) {
  auto F = [&](double t) { return a * t + b * t * t / 2.0 + c * t * t * t / 3.0; };
  return F(t0 + h) - F(t0);
}

TEST(Ab3, EachStartUpStepIsExactForItsPolynomialDegree) {
  const double h = 1.25e-3, t0 = 0.7;
  auto f = [](double a, double b, double c, double t) { return a + b * t + c * t * t; };
  const double a = 2.0, b = -3.0, c = 5.0;
  // Depth 0 (Euler): constant f.
  EXPECT_NEAR(ab3Increment(ab3Coefficients(0), h, f(a, 0, 0, t0), 1e9, 1e9), integral(a, 0, 0, t0, h), 1e-15);
  // Depth 1 (AB2): linear f; f_{n-2} must not enter.
  EXPECT_NEAR(ab3Increment(ab3Coefficients(1), h, f(a, b, 0, t0), f(a, b, 0, t0 - h), 1e9), integral(a, b, 0, t0, h),
              1e-14);
  // Depth 2 and beyond (AB3): quadratic f.
  for (const int depth : {2, 3}) {
    const double step =
        ab3Increment(ab3Coefficients(depth), h, f(a, b, c, t0), f(a, b, c, t0 - h), f(a, b, c, t0 - 2 * h));
    EXPECT_NEAR(step, integral(a, b, c, t0, h), 1e-14) << "depth " << depth;
  }
  // The coefficients of each depth sum to 1 (a constant f integrates exactly at every depth).
  for (const Ab3Coefficients& k : c_ab3Coefficients) EXPECT_NEAR(k.c0 + k.c1 + k.c2, 1.0, 1e-15);
}

TEST(Ab3, ADecayingSolutionConvergesAtThirdOrder) {
  // y' = -y, y(0) = 1, to t = 1 with the exact start-up history: halving h divides the error by ~8.
  auto errorAt = [](int steps) {
    const double h = 1.0 / steps;
    double y = std::exp(-2 * h), f1 = -std::exp(-h), f2 = -1.0;  // at t = 2h; f at h and 0
    for (int k = 2; k < steps; ++k) {
      const double f0 = -y;
      y += ab3Increment(ab3Coefficients(2), h, f0, f1, f2);
      f2 = f1, f1 = f0;
    }
    return std::abs(y - std::exp(-1.0));
  };
  const double ratio = errorAt(100) / errorAt(200);
  EXPECT_NEAR(ratio, 8.0, 0.5) << ratio;
}

}  // namespace
}  // namespace fbmr
