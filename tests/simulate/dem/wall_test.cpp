// Particle-wall contacts (docs/physics.md 3 and 11, hazards 4-6): plate and cylinder collisions,
// sliding to rolling, a resting particle, a particle on the axis.
#include <gtest/gtest.h>

#include <cmath>

#include "simulate/dem/contact/hertz_tsuji.h"
#include "tests/simulate/dem/dem_test_support.h"

namespace fbmr::dem {
namespace {

using testing::P;
constexpr double r = 0.6e-3, dt = 1.25e-6;

double particleMass() { return 900 * 4.0 / 3.0 * M_PI * r * r * r; }

struct WallHit {
  double restitution;
  int steps;
};

// A particle flying at speed v into a wall along the unit direction (dx, dy, dz) from `start`.
WallHit hitWall(const P& start, double dx, double dy, double dz, double v, bool gravity = false) {
  DemConfig c = testing::paperConfig(dt, 0.02, gravity);
  P p = start;
  p.vx = v * dx;
  p.vy = v * dy;
  p.vz = v * dz;
  DemSystem sys(c, testing::makeState({p}));
  int steps = 0;
  bool touched = false;
  for (int k = 0; k < 100000; ++k) {
    sys.step();
    const bool inContact = sys.lastContacts().wallContacts > 0;
    steps += inContact;
    touched = touched || inContact;
    if (touched && !inContact && k > 10) {
      const auto& s = sys.state();
      // Let AB3's two-step force tail act, then read the normal speed.
      sys.step();
      sys.step();
      const double vn = -(s.velocity.x[0] * dx + s.velocity.y[0] * dy + s.velocity.z[0] * dz);
      return {vn / v, steps};
    }
  }
  ADD_FAILURE() << "no wall collision";
  return {0, 0};
}

TEST(Wall, PlateCollisionMatchesHertzTimeAndTheDashpotRestitution) {
  // docs/physics.md 3: same material, m* = m, R* = R: t_c(0.5 m/s) = 39.4 us; e from alpha only.
  const double v = 0.5;
  const WallHit h = hitWall({0, 0, r + 5.3 * v * dt, 0, 0, 0}, 0, 0, -1, v);
  const double Estar = contact::effectiveYoungs(1.2e8, 0.33, 1.2e8, 0.33);
  const double tc = contact::hertzContactTime(particleMass(), Estar, r, v);
  EXPECT_NEAR(tc, 39.4e-6, 0.2e-6);
  EXPECT_NEAR(h.steps, tc / dt, 2.5);
  EXPECT_NEAR(h.restitution, 0.970, 0.004);
}

TEST(Wall, CurvedWallCollisionGivesTheSameRestitutionAsThePlate) {
  const double v = 0.5, R = 0.022;
  const double x0 = R - r - 5.3 * v * dt;  // just inside the wall, moving radially outwards
  const WallHit plate = hitWall({0, 0, r + 5.3 * v * dt, 0, 0, 0}, 0, 0, -1, v);
  const WallHit wall = hitWall({x0 / std::sqrt(2.0), x0 / std::sqrt(2.0), 0.05, 0, 0, 0}, -1 / std::sqrt(2.0),
                               -1 / std::sqrt(2.0), 0, -v);
  EXPECT_NEAR(wall.restitution, plate.restitution, 0.002);
  EXPECT_NEAR(wall.steps, plate.steps, 1.5);
}

TEST(Wall, SlidingSphereStartsRollingAtFiveSeventhsOfItsSpeed) {
  // docs/physics.md 11.4: v -> 5/7 v0 = 0.357 m/s at t = 2 v0 / (7 mu g) = 0.146 s, independent of k_t.
  const double v0 = 0.5, mu = 0.1, g = 9.81;
  const double kn = contact::hertzStiffness(contact::effectiveYoungs(1.2e8, 0.33, 1.2e8, 0.33), r);
  const double rest = std::pow(particleMass() * g / kn, 2.0 / 3.0);
  DemConfig c = testing::paperConfig(dt, 0.02, true);
  c.bedRadius_m = 1.0;  // it slides ~7 cm: keep the cylinder wall out of the way
  DemSystem sys(c, testing::makeState({{0, 0, r - rest, v0, 0, 0}}));
  const double tRoll = 2 * v0 / (7 * mu * g);
  double slipAtHalf = 0, speedAtRoll = 0;
  for (int k = 1; k * dt < 1.5 * tRoll; ++k) {
    sys.step();
    const auto& s = sys.state();
    const double slip = s.velocity.x[0] - r * s.angularVelocity.y[0];  // contact-point speed (w_y rolls +x)
    if (std::abs(k * dt - 0.5 * tRoll) < 0.5 * dt) slipAtHalf = slip;
    if (std::abs(k * dt - 1.2 * tRoll) < 0.5 * dt) speedAtRoll = s.velocity.x[0];
  }
  const auto& s = sys.state();
  EXPECT_NEAR(speedAtRoll, 5.0 / 7.0 * v0, 0.002) << "rolling speed";
  EXPECT_NEAR(s.velocity.x[0] - r * s.angularVelocity.y[0], 0.0, 1e-3) << "still slipping after t_roll";
  EXPECT_GT(slipAtHalf, 0.2) << "slip should still be large at t_roll / 2";
  EXPECT_GT(s.angularVelocity.y[0], 0.0) << "torque spins the sphere the wrong way";
}

TEST(Wall, RestingParticleHasTheHertzOverlapAndDoesNotDrift) {
  // docs/physics.md 11.6: delta = (m g / k_nw)^{2/3} = 2.4e-8 m, no drift.
  const double g = 9.81;
  const double kn = contact::hertzStiffness(contact::effectiveYoungs(1.2e8, 0.33, 1.2e8, 0.33), r);
  const double expected = std::pow(particleMass() * g / kn, 2.0 / 3.0);
  EXPECT_NEAR(expected, 2.4e-8, 0.05e-8);
  DemConfig c = testing::paperConfig(dt, 0.02, true);
  DemSystem sys(c, testing::makeState({{1e-3, -2e-3, r, 0, 0, 0}}));
  sys.run(40000);  // 50 ms: the dashpot damps the initial drop of 2.4e-8 m
  const auto& s = sys.state();
  EXPECT_NEAR(r - s.position.z[0], expected, 0.02 * expected);
  EXPECT_EQ(s.position.x[0], 1e-3);
  EXPECT_EQ(s.position.y[0], -2e-3);
  EXPECT_LT(std::abs(s.velocity.z[0]), 1e-6);
}

TEST(Wall, ParticleOnTheAxisBouncesWithoutNaN) {
  // docs/physics.md 11.22: r = 0 must not give NaN from 1/r in the cylinder-wall normal.
  DemConfig c = testing::paperConfig(dt, 0.02, true);
  DemSystem sys(c, testing::makeState({{0, 0, 2e-3, 0, 0, -0.3}}));
  sys.run(20000);
  const auto& s = sys.state();
  EXPECT_TRUE(std::isfinite(s.position.z[0]));
  EXPECT_EQ(s.position.x[0], 0.0);
  EXPECT_EQ(s.position.y[0], 0.0);
  EXPECT_GT(s.position.z[0], r - 1e-6);
}

}  // namespace
}  // namespace fbmr::dem
