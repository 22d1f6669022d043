// AB3's stability limit for the tangential contact mode (docs/physics.md 6.3): the spring is
// advanced by forward Euler and drives the contact-point velocity through AB3, which is stable for
// omega_t dt <= sqrt(12/11), omega_t = sqrt(7 k_t / (2 m*)), k_t = 8 G* sqrt(R* delta). Checked
// here on a sticking contact held at a fixed overlap (a vibration that decays just below the
// bound and grows just above it), and the start-up check that refuses a step beyond the limit of
// the fastest impact (5 m/s) with one line naming integration.time_step_s.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/errors.h"
#include "simulate/dem/contact_time_step.h"
#include "tests/simulate/dem/dem_test_support.h"

namespace fbmr::dem {
namespace {

constexpr double c_radius_m = 0.6e-3;
const double c_mass_kg = 900.0 * 4.0 / 3.0 * M_PI * std::pow(c_radius_m, 3);
// Same material on both sides: 1/E* = 2 (1 - nu^2)/E, 1/G* = 2 (2 - nu)/G, G = E / (2 (1 + nu)).
const double c_estar_pa = 1.2e8 / (2 * (1 - 0.33 * 0.33));
const double c_gstar_pa = 1.2e8 / (2 * (1 + 0.33)) / (2 * (2 - 0.33));
const double c_bound = std::sqrt(12.0 / 11.0);

// The largest |u| of the contact point (v_x - R w_y) over 3000 steps and over the last 300 of
// them, for a sphere pressed onto the plate to the overlap delta by a held force k_n delta^{3/2},
// with a friction so high that it sticks, started with u = 1 mm/s.
struct Vibration {
  double peak_m_s = 0.0, late_m_s = 0.0;
};
Vibration pressedVibration(double delta_m, double omegaDt) {
  const double kt = 8 * c_gstar_pa * std::sqrt(c_radius_m * delta_m);
  const double omegaT = std::sqrt(3.5 * kt / c_mass_kg);
  DemConfig c = testing::paperConfig(omegaDt / omegaT, 0.0);
  c.particle.friction = c.wall.friction = 100.0;
  c.particle.alphaT = c.wall.alphaT = 0.0;
  c.maxOverlapFraction = 1.0;
  DemSystem sys(c, testing::makeState({{0, 0, c_radius_m - delta_m, 1e-3, 0, 0}}));
  const double press_N = 4.0 / 3.0 * c_estar_pa * std::sqrt(c_radius_m) * std::pow(delta_m, 1.5);
  testing::HeldForce hold({0.0}, {-press_N});
  sys.addExternalForce(&hold);
  Vibration v;
  try {
    for (int k = 0; k < 3000; ++k) {
      sys.step();
      const auto& s = sys.state();
      const double u = std::fabs(s.velocity.x[0] - c_radius_m * s.angularVelocity.y[0]);
      v.peak_m_s = std::max(v.peak_m_s, u);
      if (k >= 2700) v.late_m_s = std::max(v.late_m_s, u);
    }
  } catch (const InstabilityError&) {
    v.peak_m_s = INFINITY;  // it grew until it left the domain
  }
  return v;
}

TEST(TangentialStability, StickingSpringDecaysBelowTheBoundAndGrowsAbove) {
  // delta = 12 um: the peak overlap of a 1 m/s impact on the plate (omega_n dt stays below 0.7236).
  const Vibration below = pressedVibration(12e-6, 0.97 * c_bound);
  const Vibration above = pressedVibration(12e-6, 1.03 * c_bound);
  EXPECT_LE(below.peak_m_s, 1.05e-3) << "stable: never far above the start (Euler and AB2 start-up steps)";
  EXPECT_LT(below.late_m_s, 0.5e-3) << "stable, and weakly damped by AB3";
  EXPECT_GT(above.peak_m_s, 1.0) << "unstable: the spring's vibration grows a thousandfold";
}

TEST(TangentialStability, LimitIsTheBoundOverTheTangentialRateOfAFiveMetrePerSecondPairImpact) {
  // Independently: the Hertz peak overlap of a head-on pair impact at 5 m/s (m* = m/2, R* = R/2).
  const double mStar = 0.5 * c_mass_kg, Rstar = 0.5 * c_radius_m, v = 5.0;
  const double delta = std::pow(15 * mStar * v * v / (16 * c_estar_pa * std::sqrt(Rstar)), 0.4);
  const double omegaT = std::sqrt(3.5 * 8 * c_gstar_pa * std::sqrt(Rstar * delta) / mStar);
  const Ab3StepLimit limit = ab3StepLimit(testing::paperConfig(), c_radius_m, c_mass_kg);
  EXPECT_STREQ(limit.mode, "tangential");
  EXPECT_STREQ(limit.contact, "pair");
  EXPECT_NEAR(limit.step_s / (c_bound / omegaT), 1.0, 1e-12) << "limit " << limit.step_s << " s";
  EXPECT_NEAR(limit.step_s, 3.34e-6, 0.01e-6);
}

TEST(TangentialStability, ObliqueCollisionBeyondTheLimitIsRefusedWithOneLine) {
  // The 45-degree particle-plate impact (v_x = 1, v_z = -1 m/s, mu = 0.1) of the paper's
  // material: at 3.5 and 4 us the step is refused before the first step, naming the key.
  for (double dt : {3.5e-6, 4e-6}) {
    const DemConfig c = testing::paperConfig(dt);
    try {
      checkContactTimeStep(c, c_radius_m, c_mass_kg);
      ADD_FAILURE() << "dt = " << dt << " s accepted";
    } catch (const InstabilityError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
      EXPECT_EQ(msg.rfind("integration.time_step_s = ", 0), 0u) << msg;
      EXPECT_NE(msg.find("tangential contact mode"), std::string::npos) << msg;
      EXPECT_NE(msg.find("3.34e-06 s"), std::string::npos) << msg;
    }
  }
  // The paper's step and 3 us pass; so does velocity Verlet (another scheme, not checked here).
  EXPECT_NO_THROW(checkContactTimeStep(testing::paperConfig(1.25e-6), c_radius_m, c_mass_kg));
  EXPECT_NO_THROW(checkContactTimeStep(testing::paperConfig(3e-6), c_radius_m, c_mass_kg));
  DemConfig verlet = testing::paperConfig(4e-6);
  verlet.integrator = Integrator::velocityVerlet;
  EXPECT_NO_THROW(checkContactTimeStep(verlet, c_radius_m, c_mass_kg));
}

TEST(TangentialStability, ObliqueCollisionAtThePapersStepSlidesAsCoulombSays) {
  // Sliding throughout (v_t / v_n = 1 > (7/2) mu (1 + e)): v_x drops by mu (1 + e) v_n, never
  // reverses; at 1.25 us and at 3 us, the largest step the check accepts here.
  for (double dt : {1.25e-6, 3e-6}) {
    DemConfig c = testing::paperConfig(dt);
    const double gap = 5.3 * dt;
    DemSystem sys(c, testing::makeState({{0, 0, c_radius_m + gap, 1.0, 0, -1.0}}));
    bool touched = false;
    for (int k = 0; k < 10000; ++k) {
      sys.step();
      touched = touched || sys.state().position.z[0] < c_radius_m;
      if (touched && sys.state().position.z[0] > c_radius_m + 2 * gap) break;
    }
    const double e = sys.state().velocity.z[0];
    EXPECT_NEAR(sys.state().velocity.x[0], 1.0 - 0.1 * (1 + e), 2e-3) << "dt = " << dt << ", e = " << e;
  }
}

}  // namespace
}  // namespace fbmr::dem
