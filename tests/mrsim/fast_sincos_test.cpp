#include "mrsim/fast_sincos.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fbmr::mr {

TEST(FastSinCos, MatchesLibmToFewUlpOverThePhaseRange) {
  double worst = 0.0;
  for (int k = -200000; k <= 200000; ++k) {
    const double x = k * 0.0123456789;  // |x| up to 2469 rad, all quadrants
    double s, c;
    fastSinCos(x, s, c);
    worst = std::max({worst, std::abs(s - std::sin(x)), std::abs(c - std::cos(x))});
  }
  EXPECT_LT(worst, 4e-16) << "largest |fastSinCos - libm| over |x| < 2469 rad";
}

TEST(FastSinCos, QuadrantBoundariesAndSigns) {
  const double pi = 3.14159265358979323846;
  for (double x :
       {0.0, pi / 4, pi / 2, 3 * pi / 4, pi, -pi / 2, -pi, 1e4, -1e4, 0.785398163397448, -2.356194490192345}) {
    double s, c;
    fastSinCos(x, s, c);
    EXPECT_NEAR(s, std::sin(x), 4e-16) << "x = " << x;
    EXPECT_NEAR(c, std::cos(x), 4e-16) << "x = " << x;
  }
}

}  // namespace fbmr::mr
