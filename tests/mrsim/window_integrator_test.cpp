#include "mrsim/window_integrator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "mr_test_support.h"
#include "mrsim/slice.h"

namespace fbmr::mr {

namespace {
// Feeds one window of the motion straight into an integrator.
void runWindow(WindowIntegrator& w, const SequenceParams& p, std::size_t n, const test::MotionFn& motion) {
  std::vector<double> pos(3 * n), vel(3 * n), rad(n, 0.6e-3);
  for (int s = 0; s < p.samplesPerWindow(); ++s) {
    for (std::size_t i = 0; i < n; ++i) {
      const auto m = motion(i, s * p.sampleInterval_s);
      pos[3 * i] = m.x, pos[3 * i + 1] = m.y, pos[3 * i + 2] = m.z;
      vel[3 * i] = m.vx, vel[3 * i + 1] = m.vy, vel[3 * i + 2] = m.vz;
    }
    w.addSample(s, pos, s == 0 ? std::span<const double>(rad) : std::span<const double>(),
                s == 0 ? std::span<const double>(vel) : std::span<const double>());
  }
}
}  // namespace

// docs/mr-sequence.md: the flow phase of a particle at constant velocity is gamma v G Delta delta 2/pi
// (negative in phi for +G: the image phase exp(-i phi) then reads upward motion as positive).
TEST(WindowIntegrator, ConstantVelocityFlowPhaseIsExact) {
  for (const char* motion : {"true", "false"}) {
    const SequenceParams p =
        SequenceParams::fromScene(test::scene({std::string("mr.motion_during_sequence=") + motion}));
    const WindowLayout layout = WindowLayout::build(p);
    WindowIntegrator w(p, layout);
    const double v[3] = {0.1, -0.25, 0.013}, z0[3] = {0.02, 0.001, 0.06};
    runWindow(w, p, 3,
              [&](std::size_t i, double t) { return test::Motion3{0.004, 0.0, z0[i] + v[i] * t, 0.0, 0.0, v[i]}; });
    for (std::size_t i = 0; i < 3; ++i) {
      const double expected =
          -p.gamma_rad_s_T * v[i] * p.flowGradient_T_m * p.flowSeparation_s * p.flowLobeDuration_s * 2 / M_PI;
      EXPECT_NEAR(w.flowPhase(i) / expected, 1.0, 1e-12) << "v = " << v[i] << ", motion_during_sequence = " << motion;
    }
  }
}

TEST(WindowIntegrator, ReadPhaseOfAMovingParticleIsExactForLinearMotion) {
  const SequenceParams p = SequenceParams::fromScene(test::scene());
  const WindowLayout layout = WindowLayout::build(p);
  WindowIntegrator w(p, layout);
  const double x0 = 0.011, vx = 0.3;
  runWindow(w, p, 1, [&](std::size_t, double t) { return test::Motion3{x0 + vx * t, 0.0, 0.02, vx, 0.0, 0.0}; });
  // gamma int_0^{t_j} G_x(t) (x0 + vx t) dt, by the analytic moments of the two x lobes.
  for (int j : {0, 17, 32, 63}) {
    const Moments m = readMoments(p, 0.0, p.readoutTime_s(j));  // i1 about t = 0
    const double expected = p.gamma_rad_s_T * (m.i0 * x0 + m.i1 * vx);
    EXPECT_NEAR(w.readPhase(j, 0), expected, 1e-12 * std::abs(expected) + 1e-12) << "j = " << j;
  }
}

// A static particle gives the analytic plane wave in k-space (docs/mr-sequence.md, "Grid").
TEST(WindowIntegrator, StaticParticleGivesThePlaneWave) {
  const SequenceParams p = SequenceParams::fromScene(test::scene({"mr.t2star=false"}));
  Acquisition acq(p, "test");
  const double x = 0.0071, y = 0.0004, z = 0.0213, r = 0.6e-3;
  test::feedAll(acq, p, 1, [&](std::size_t, double) { return test::Motion3{x, y, z, 0, 0, 0}; });
  const KSpace& k = acq.kspace();
  const double sigma_m = p.sliceGeometry.gaussianSigma_m;
  const double rhoW = signalDensity(r) * std::exp(-y * y / (2 * sigma_m * sigma_m));  // eq 5
  double worst = 0.0;
  for (int f = 0; f < 3; ++f)
    for (int l = 0; l < p.grid.nz; ++l)
      for (int j = 0; j < p.grid.nx; ++j) {
        const double phi =
            2 * M_PI * ((j - 32) * (x - p.isocentreX_m) / p.fovX_m() + (l - 32) * (z - p.isocentreZ_m) / p.fovZ_m());
        const std::complex<double> expected = std::polar(rhoW, -phi);
        const std::size_t at = k.index(f, l, j);
        worst = std::max(worst, std::abs(std::complex<double>(k.re[at], k.im[at]) - expected) / rhoW);
      }
  EXPECT_LT(worst, 1e-11) << "largest relative deviation from rho w exp(-i 2 pi k.r)";
}

TEST(WindowIntegrator, AJumpIsDroppedAndCounted) {
  const SequenceParams p = SequenceParams::fromScene(test::scene());
  const WindowLayout layout = WindowLayout::build(p);
  AcquisitionStats stats;
  // Particle 0 moves smoothly; particle 1 wraps from the bed top to the bottom mid-window
  // (periodic re-entry); particle 2 crosses the top of the coil region; particle 3 sits above it.
  auto motion = [&](std::size_t i, double t) {
    switch (i) {
      case 0:
        return test::Motion3{0.003, 0.0, 0.01 + 0.1 * t, 0, 0, 0.1};
      case 1:
        return test::Motion3{-0.003, 0.0, std::fmod(0.02985 + 0.1 * t, 0.03), 0, 0, 0.1};
      case 2:
        return test::Motion3{0.0, 0.0, p.coilZMax_m - 1e-4 + 0.1 * t, 0, 0, 0.1};
      default:
        return test::Motion3{0.0, 0.0, p.coilZMax_m + 0.01, 0, 0, 0.0};
    }
  };
  WindowIntegrator all(p, layout), alone(p, layout);
  KSpace kAll(p.grid.nx, p.grid.nz, p.flowGradient_T_m), kAlone = kAll;
  runWindow(all, p, 4, motion);
  all.finishWindow(5, kAll, stats);
  EXPECT_TRUE(all.contributes(0));
  EXPECT_FALSE(all.contributes(1));
  EXPECT_FALSE(all.contributes(2));
  EXPECT_FALSE(all.contributes(3));
  EXPECT_EQ(stats.droppedJump, 1u);
  EXPECT_EQ(stats.droppedCoilCrossing, 1u);
  EXPECT_EQ(stats.outsideCoil, 1u);
  EXPECT_EQ(stats.contributing, 1u);
  EXPECT_EQ(stats.dropped(), 2u);
  AcquisitionStats ignored;
  runWindow(alone, p, 1, motion);
  alone.finishWindow(5, kAlone, ignored);
  EXPECT_EQ(kAll.re, kAlone.re) << "dropped particles must add nothing";
  EXPECT_EQ(kAll.im, kAlone.im);
}

}  // namespace fbmr::mr
