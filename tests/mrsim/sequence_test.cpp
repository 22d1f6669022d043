#include "mrsim/sequence.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/errors.h"
#include "mr_test_support.h"
#include "tests/support/choice_names.h"

namespace fbmr::mr {

namespace {
// Simpson's rule for the moments of a component over [a, b], as an independent check.
template <class G>
Moments numericMoments(G g, double a, double b) {
  const int n = 2000;
  const double h = (b - a) / n;
  Moments m;
  for (int k = 0; k <= n; ++k) {
    const double t = a + k * h, w = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
    m.i0 += w * g(t) * h / 3;
    m.i1 += w * g(t) * (t - a) * h / 3;
  }
  return m;
}
}  // namespace

TEST(Sequence, SineLobeMomentsMatchQuadrature) {
  const double t0 = 0.05e-3, d = 0.56e-3;
  auto g = [&](double t) { return (t >= t0 && t <= t0 + d) ? 0.045 * std::sin(M_PI * (t - t0) / d) : 0.0; };
  for (double a : {0.0, 0.1e-3, 0.3e-3, 0.6e-3}) {
    const double b = a + 1e-5;
    const Moments exact = sineLobeMoments(0.045, t0, d, a, b),
                  num = numericMoments(g, std::max(a, t0), std::min(b, t0 + d));
    const double shift = std::max(a, t0) - a;  // numeric moments are about max(a, t0)
    EXPECT_NEAR(exact.i0, num.i0, 1e-12 * 0.045 * 1e-5) << "a = " << a;
    EXPECT_NEAR(exact.i1, num.i1 + shift * num.i0, 1e-12 * 0.045 * 1e-10) << "a = " << a;
  }
}

TEST(Sequence, RectMomentsClipToTheLobe) {
  const Moments m = rectMoments(2.0, 1.0, 2.0, 0.5, 1.5);  // lobe covers [1, 1.5] of [0.5, 1.5]
  EXPECT_DOUBLE_EQ(m.i0, 1.0);
  EXPECT_DOUBLE_EQ(m.i1, 2.0 * (1.0 * 1.0 - 0.5 * 0.5) / 2.0);
  EXPECT_EQ(rectMoments(2.0, 1.0, 2.0, 3.0, 4.0).i0, 0.0);
}

TEST(Sequence, DefaultsGiveTheDocumentedGradientsAndLimit) {
  const SequenceParams p = SequenceParams::fromScene(test::scene());
  EXPECT_EQ(p.samplesPerWindow(), 339);
  EXPECT_NEAR(p.fovX_m(), 60.16e-3, 1e-12);
  EXPECT_NEAR(p.fovZ_m(), 66.56e-3, 1e-12);
  EXPECT_NEAR(p.readoutTime_s(0), 2.74e-3, 1e-15);
  EXPECT_NEAR(p.readoutTime_s(63), 3.37e-3, 1e-15);
  // |v| up to about 0.37 m/s is encoded without wrap (docs/mr-sequence.md, step 3).
  EXPECT_NEAR(p.encodingLimit_m_s(), 0.3662, 5e-4);
}

TEST(Sequence, LayoutMomentsGiveKSpaceSteps) {
  const SequenceParams p = SequenceParams::fromScene(test::scene());
  const WindowLayout w = WindowLayout::build(p);
  ASSERT_EQ(w.x.size(), 338u);
  // gamma int_0^{t_j} G_x = 2 pi (j - 32) / FOV_x: k_x = 0 at the echo.
  for (int j : {0, 10, 32, 63})
    EXPECT_NEAR(w.readPhasePerX[static_cast<std::size_t>(j)], 2 * M_PI * (j - 32) / p.fovX_m(), 1e-9) << "j = " << j;
  EXPECT_NEAR(w.pePhasePerZ, 2 * M_PI / p.fovZ_m(), 1e-9);
  EXPECT_NEAR(w.flowPhasePerZ, 0.0, 1e-9);  // balanced lobes: no phase for a static particle
  const double expected = -p.gamma_rad_s_T * p.flowGradient_T_m * p.flowSeparation_s * p.flowLobeDuration_s * 2 / M_PI;
  EXPECT_NEAR(w.flowPhasePerVz / expected, 1.0, 1e-12);
  EXPECT_EQ(w.readInterval[0], 273);  // t_0 = 2.74 ms is sample 274, the end of interval 273
  EXPECT_NEAR((w.sliceInterval + w.sliceFraction) * w.h_s, 1.53e-3, 1e-15);
}

TEST(Sequence, ReadoutBetweenSamplesUsesPartialMoments) {
  const SequenceParams p =
      SequenceParams::fromScene(test::scene({"mr.echo_time_s=3.055e-3", "mr.readout_start_s=2.735e-3"}));
  const WindowLayout w = WindowLayout::build(p);
  EXPECT_EQ(w.readInterval[0], 273);  // t_0 = 2.735 ms is halfway through [2.73, 2.74]
  for (int j : {0, 32, 63})
    EXPECT_NEAR(w.readPhasePerX[static_cast<std::size_t>(j)], 2 * M_PI * (j - 32) / p.fovX_m(), 1e-9);
}

TEST(Sequence, InconsistentTimingsAreInputErrors) {
  EXPECT_THROW(SequenceParams::fromScene(test::scene({"mr.flow_separation_s=2.3e-3"})), InputError);
  EXPECT_THROW(SequenceParams::fromScene(test::scene({"mr.window_s=3.0e-3"})), InputError);
  EXPECT_THROW(SequenceParams::fromScene(test::scene({"mr.coil_z_max_m=-1"})), InputError);
  try {
    SequenceParams::fromScene(test::scene({"mr.flow_separation_s=2.3e-3"}));
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mr.flow_separation_s"), std::string::npos) << e.what();
  }
}

TEST(SequenceParams, SliceAndOrderNamesAreTheSchemasChoices) {
  ::fbmr::testing::expectSchemaChoices(c_sliceShapeNames, "mr.slice");
  ::fbmr::testing::expectSchemaChoices(c_phaseOrderNames, "mr.phase_order");
}

}  // namespace fbmr::mr
