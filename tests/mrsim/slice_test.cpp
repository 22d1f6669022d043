// mrsim's slice (mrsim/slice.h): the scene's profile about the scene's centre, on the laws of
// common/slice_weights.h (eq 3, 5), and the signal density (the particle's volume).
#include "mrsim/slice.h"

#include <gtest/gtest.h>

#include <cmath>

#include "mr_test_support.h"

namespace fbmr::mr {

TEST(Slice, GaussianIsOneTenthTwoAndAHalfMillimetresFromTheCentre) {
  // docs/mr-sequence.md: sigma = 1.165 mm gives w = 1/10 at |y - y_c| = 2.5 mm.
  const SequenceParams p = SequenceParams::fromScene(test::scene({"slice.centre_y_m=0.3e-3"}));
  EXPECT_NEAR(sliceWeight(p, 2.8e-3), 0.1, 1e-3);
  EXPECT_NEAR(sliceWeight(p, -2.2e-3), 0.1, 1e-3);
  EXPECT_DOUBLE_EQ(sliceWeight(p, 0.3e-3), 1.0);
  EXPECT_NEAR(sliceWeight(p, 0.3e-3 + 1.165e-3), std::exp(-0.5), 1e-15);
}

TEST(Slice, TophatIsOneInsideOnly) {
  const SequenceParams p = SequenceParams::fromScene(test::scene({"mr.slice=tophat", "slice.centre_y_m=-1e-3"}));
  EXPECT_EQ(sliceWeight(p, 1.49e-3), 1.0);
  EXPECT_EQ(sliceWeight(p, -3.49e-3), 1.0);
  EXPECT_EQ(sliceWeight(p, 1.51e-3), 0.0);
  EXPECT_EQ(sliceWeight(p, -3.51e-3), 0.0);
}

TEST(Slice, SignalDensityIsTheVolume) { EXPECT_NEAR(signalDensity(0.6e-3), 4.0 / 3.0 * M_PI * 0.216e-9, 1e-24); }

}  // namespace fbmr::mr
