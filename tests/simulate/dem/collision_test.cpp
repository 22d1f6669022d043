// Binary collisions against docs/physics.md 2.5 and 11 (hazards 1-3): restitution, contact duration,
// energy conservation without damping, under-resolved steps, attraction at separation.
#include <gtest/gtest.h>

#include <cmath>

#include "common/errors.h"
#include "simulate/dem/contact/hertz_tsuji.h"
#include "tests/simulate/dem/dem_test_support.h"

namespace fbmr::dem {
namespace {

using testing::P;

struct Outcome {
  double restitution;
  int contactSteps;
  double minNormalForce_N;  // most negative (attractive) pair force along the normal
  double peakForce_N;
};

// Two equal spheres approaching head-on along x at relative speed v, started just apart.
Outcome collide(double v, double dt, double alphaN, Integrator integrator = Integrator::ab3) {
  DemConfig c = testing::paperConfig(dt, alphaN);
  c.integrator = integrator;
  // Start 5.3 steps of free flight apart, so AB3 is fully primed (constant-velocity history)
  // when the contact begins, as in docs/physics.md's table.
  const double r = 0.6e-3, gap = 0.5 * 5.3 * v * dt;
  DemSystem sys(c, testing::makeState({{-(r + gap), 0, 0.05, 0.5 * v, 0, 0}, {r + gap, 0, 0.05, -0.5 * v, 0, 0}}));
  Outcome out{0, 0, 0, 0};
  bool touched = false;
  for (int k = 0; k < 200000; ++k) {
    sys.step();
    const auto& s = sys.state();
    const double dist = s.position.x[1] - s.position.x[0];
    const bool inContact = dist < 2 * r;
    if (inContact) {
      touched = true;
      ++out.contactSteps;
      // Force on particle 0 along +x is -F_n (repulsive pushes it to -x): a positive force is attraction.
      const double fx = s.accel1.x[0] * s.mass[0];
      out.minNormalForce_N = std::max(out.minNormalForce_N, fx);
      out.peakForce_N = std::max(out.peakForce_N, -fx);
    }
    if (touched && !inContact && dist > 2 * r + 2 * gap) {
      out.restitution = (s.velocity.x[1] - s.velocity.x[0]) / v;
      return out;
    }
  }
  ADD_FAILURE() << "collision at v = " << v << " did not finish";
  return out;
}

// AB3 at the paper's step. docs/physics.md 11.1 quotes e = 0.971 / 0.968 / 0.965 (alpha_n = 0.02) and
// 0.9985 / 0.9958 / 0.9921 (alpha_n = 0). Those figures read the speed at the first separated step,
// while AB3 still applies the -16 a_{n-1} + 5 a_{n-2} tail of the contact for two more steps; the
// settled values, averaged over 16 contact phases with an independent reduced-mass AB3 (m* d'' =
// -k d^1.5 - alpha sqrt(m* k) d^0.25 d'), are 0.9715 / 0.9701 / 0.9674 and 0.9991 / 0.9978 / 0.9950,
// with a spread over phases of at most +-0.0010. These are what the two-body DEM must reproduce.
TEST(Collision, RestitutionAndDurationMatchReducedAb3AndHertz) {
  const double speeds[] = {0.1, 0.5, 2.0}, expectedE[] = {0.9715, 0.9701, 0.9674};
  for (int k = 0; k < 3; ++k) {
    const Outcome o = collide(speeds[k], 1.25e-6, 0.02);
    EXPECT_NEAR(o.restitution, expectedE[k], 0.0015) << "v = " << speeds[k];
    // Duration against the Hertz formula (docs/physics.md 2.5), within 2 steps.
    const double m = 900 * 4.0 / 3.0 * M_PI * std::pow(0.6e-3, 3);
    const double Estar = contact::effectiveYoungs(1.2e8, 0.33, 1.2e8, 0.33);
    const double tc = contact::hertzContactTime(0.5 * m, Estar, 0.3e-3, speeds[k]);
    EXPECT_NEAR(o.contactSteps, tc / 1.25e-6, 2.5) << "v = " << speeds[k] << ", Hertz t_c = " << tc;
  }
}

TEST(Collision, UndampedLosesOnlyAb3sOwnDissipationAndConvergesToElastic) {
  const double speeds[] = {0.1, 0.5, 2.0}, expectedE[] = {0.9991, 0.9978, 0.9950};
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(collide(speeds[k], 1.25e-6, 0.0).restitution, expectedE[k], 0.0010);
  const double fine = collide(0.5, 1.25e-7, 0.0).restitution;
  EXPECT_NEAR(fine, 1.0, 1e-4) << "AB3 at dt = 0.125 us should conserve energy";
  // And the damped law converges to the speed-independent RK4 value of docs/physics.md 2.2: 0.972.
  EXPECT_NEAR(collide(0.5, 1.25e-7, 0.02).restitution, 0.972, 0.001);
  EXPECT_LE(fine, 1.0 + 1e-9) << "restitution above 1 means energy is created";
}

TEST(Collision, SpeedIndependentRestitutionWithVelocityVerlet) {
  // The Tsuji dashpot makes e independent of speed (docs/physics.md 2.2): 0.972 at fine resolution.
  const double e1 = collide(0.1, 2e-7, 0.02, Integrator::velocityVerlet).restitution;
  const double e2 = collide(2.0, 2e-7, 0.02, Integrator::velocityVerlet).restitution;
  EXPECT_NEAR(e1, 0.972, 0.003);
  EXPECT_NEAR(e2, 0.972, 0.003);
}

TEST(Collision, UnderResolvedStepLosesEnergyAsPredicted) {
  // docs/physics.md 11.2: at dt = 5 us, e falls to about 0.84 at 0.5 m/s (a sign of under-resolution).
  EXPECT_NEAR(collide(0.5, 5e-6, 0.02).restitution, 0.84, 0.03);
}

TEST(Collision, AttractionBeforeSeparationIsTinyAndDocumented) {
  // docs/physics.md 11.3: the dashpot is not clipped; the attraction stays a small fraction of the peak.
  const Outcome o = collide(0.5, 1.25e-6, 0.02);
  EXPECT_LT(o.minNormalForce_N, 0.02 * o.peakForce_N) << "peak " << o.peakForce_N << " N";
}

TEST(Collision, TooLargeStepIsCaughtAsInstability) {
  // Far beyond the AB3 limit the overlap explodes: InstabilityError naming the step and the cause.
  DemConfig c = testing::paperConfig(4e-5, 0.02);
  const double r = 0.6e-3;
  DemSystem sys(c, testing::makeState({{-(r + 1e-7), 0, 0.05, 1.0, 0, 0}, {r + 1e-7, 0, 0.05, -1.0, 0, 0}}));
  try {
    for (int k = 0; k < 1000; ++k) sys.step();
    FAIL() << "no InstabilityError at dt = 40 us";
  } catch (const InstabilityError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("step "), std::string::npos) << msg;
    EXPECT_NE(msg.find("time_step_s"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace fbmr::dem
