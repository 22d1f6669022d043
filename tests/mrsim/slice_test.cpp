#include "mrsim/slice.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fbmr::mr {

TEST(Slice, GaussianIsOneTenthAtTwoAndAHalfMillimetres) {
  // docs/mr-sequence.md: sigma = 1.165 mm gives w = 1/10 at |y| = 2.5 mm.
  EXPECT_NEAR(gaussianSliceWeight(2.5e-3, 0.0, 1.165e-3), 0.1, 1e-3);
  EXPECT_NEAR(gaussianSliceWeight(-2.5e-3, 0.0, 1.165e-3), 0.1, 1e-3);
  EXPECT_DOUBLE_EQ(gaussianSliceWeight(0.3e-3, 0.3e-3, 1.165e-3), 1.0);
}

TEST(Slice, TophatIsOneInsideOnly) {
  EXPECT_EQ(tophatSliceWeight(2.49e-3, 0.0, 2.5e-3), 1.0);
  EXPECT_EQ(tophatSliceWeight(-2.49e-3, 0.0, 2.5e-3), 1.0);
  EXPECT_EQ(tophatSliceWeight(2.51e-3, 0.0, 2.5e-3), 0.0);
}

TEST(Slice, SignalDensityIsTheVolume) {
  EXPECT_NEAR(signalDensity(0.6e-3), 4.0 / 3.0 * M_PI * 0.216e-9, 1e-24);
}

}  // namespace fbmr::mr
