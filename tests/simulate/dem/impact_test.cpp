// Impacts at 5 m/s, the fastest a bubble's wake or a splash throws a particle, against the Hertz
// closed forms (docs/physics.md 2.5): peak overlap delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5)
// and contact time t_c = 2.87 (m*^2 / (R* E*^2 v))^(1/5), for a particle pair and for a particle
// on the distributor plate; and at the paper's step the same impacts stay bounded and lose energy.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/simulate/dem/dem_test_support.h"

namespace fbmr::dem {
namespace {

constexpr double c_radius_m = 0.6e-3, c_density_kg_m3 = 900.0, c_youngs_pa = 1.2e8, c_poisson = 0.33;
constexpr double c_speed_m_s = 5.0;

double sphereMass_kg() { return c_density_kg_m3 * 4.0 / 3.0 * M_PI * std::pow(c_radius_m, 3); }
// Two bodies of the same material: 1/E* = 2 (1 - nu^2) / E.
double effectiveYoungs_pa() { return c_youngs_pa / (2 * (1 - c_poisson * c_poisson)); }
double hertzPeakOverlap_m(double mStar, double Rstar, double v) {
  return std::pow(15 * mStar * v * v / (16 * effectiveYoungs_pa() * std::sqrt(Rstar)), 0.4);
}
double hertzContactTime_s(double mStar, double Rstar, double v) {
  return 2.87 * std::pow(mStar * mStar / (Rstar * std::pow(effectiveYoungs_pa(), 2) * v), 0.2);
}

struct Impact {
  double peakOverlap_m = 0;
  int contactSteps = 0;
  double reboundSpeed_m_s = 0;
};

// A pair head-on along x at relative speed v (each at v/2), or one sphere onto the plate (z = 0).
Impact impact(bool onPlate, double dt, double alphaN) {
  const double v = c_speed_m_s, gap = 5.3 * v * dt;  // AB3 primed by free flight before contact
  DemSystem sys(testing::paperConfig(dt, alphaN),
                onPlate ? testing::makeState({{0, 0, c_radius_m + gap, 0, 0, -v}})
                        : testing::makeState({{-(c_radius_m + gap), 0, 0.05, 0.5 * v, 0, 0},
                                              {c_radius_m + gap, 0, 0.05, -0.5 * v, 0, 0}}));
  Impact out;
  bool touched = false;
  for (int k = 0; k < 400000; ++k) {
    sys.step();
    const auto& s = sys.state();
    const double overlap =
        onPlate ? c_radius_m - s.position.z[0] : 2 * c_radius_m - (s.position.x[1] - s.position.x[0]);
    if (overlap > 0) {
      touched = true;
      ++out.contactSteps;
      out.peakOverlap_m = std::max(out.peakOverlap_m, overlap);
    } else if (touched && overlap < -2 * gap) {
      out.reboundSpeed_m_s = onPlate ? s.velocity.z[0] : s.velocity.x[1] - s.velocity.x[0];
      return out;
    }
  }
  ADD_FAILURE() << (onPlate ? "plate" : "pair") << " impact did not finish";
  return out;
}

TEST(Impact, PairAtFiveMetresPerSecondFollowsHertz) {
  const double dt = 1.25e-7, mStar = 0.5 * sphereMass_kg(), Rstar = 0.5 * c_radius_m;
  const Impact o = impact(false, dt, 0.0);
  const double delta = hertzPeakOverlap_m(mStar, Rstar, c_speed_m_s),
               tc = hertzContactTime_s(mStar, Rstar, c_speed_m_s);
  EXPECT_NEAR(o.peakOverlap_m / delta, 1.0, 2e-3) << "Hertz peak overlap " << delta << " m";
  EXPECT_NEAR(o.contactSteps * dt, tc, 2 * dt) << "Hertz contact time " << tc << " s";
  EXPECT_NEAR(o.reboundSpeed_m_s / c_speed_m_s, 1.0, 1e-4) << "undamped: the pair separates at its approach speed";
  EXPECT_LE(o.reboundSpeed_m_s, c_speed_m_s * (1 + 1e-9)) << "energy created in the impact";
}

TEST(Impact, SphereOnThePlateAtFiveMetresPerSecondFollowsHertz) {
  // Sphere on a flat wall of the same material: m* = m, R* = R.
  const double dt = 1.25e-7, m = sphereMass_kg();
  const Impact o = impact(true, dt, 0.0);
  const double delta = hertzPeakOverlap_m(m, c_radius_m, c_speed_m_s),
               tc = hertzContactTime_s(m, c_radius_m, c_speed_m_s);
  EXPECT_NEAR(o.peakOverlap_m / delta, 1.0, 2e-3) << "Hertz peak overlap " << delta << " m";
  EXPECT_NEAR(o.contactSteps * dt, tc, 2 * dt) << "Hertz contact time " << tc << " s";
  EXPECT_NEAR(o.reboundSpeed_m_s / c_speed_m_s, 1.0, 1e-4);
  EXPECT_LE(o.reboundSpeed_m_s, c_speed_m_s * (1 + 1e-9)) << "energy created in the impact";
}

TEST(Impact, AtThePapersStepFiveMetresPerSecondStaysBoundedAndDissipates) {
  // The paper's 1.25 us resolves a 5 m/s Hertz contact in about 10 steps: the overlap stays within
  // a few per cent of the closed form and the damped impact loses energy, never gains it.
  for (bool onPlate : {false, true}) {
    const double mStar = onPlate ? sphereMass_kg() : 0.5 * sphereMass_kg();
    const double Rstar = onPlate ? c_radius_m : 0.5 * c_radius_m;
    const Impact o = impact(onPlate, 1.25e-6, 0.02);
    const double delta = hertzPeakOverlap_m(mStar, Rstar, c_speed_m_s);
    EXPECT_GT(o.contactSteps, 8) << (onPlate ? "plate" : "pair");
    EXPECT_NEAR(o.peakOverlap_m / delta, 1.0, 0.05) << (onPlate ? "plate" : "pair");
    EXPECT_LT(o.peakOverlap_m, 0.04 * 2 * c_radius_m) << "overlap beyond 4 % of d";
    EXPECT_GT(o.reboundSpeed_m_s / c_speed_m_s, 0.9) << (onPlate ? "plate" : "pair");
    EXPECT_LT(o.reboundSpeed_m_s / c_speed_m_s, 1.0) << (onPlate ? "plate" : "pair") << ": damped impact gained energy";
  }
}

}  // namespace
}  // namespace fbmr::dem
