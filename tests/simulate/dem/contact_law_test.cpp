// Contact laws chosen by name (contact.model, simulate/dem/contact/contact_laws.h): the registry
// against the scene schema, the scene keys each law reads, and the linear spring-dashpot law
// against its closed forms (docs/physics.md 2.6): e = exp(-pi zeta / sqrt(1 - zeta^2)) and
// t_c = pi / sqrt(k_n/m* (1 - zeta^2)) for a head-on collision, whatever the speed, and the
// Coulomb limit of an oblique impact that slides throughout: the tangential impulse is mu times the
// normal one, so v_t drops by mu (1 + e) v_n and the spin grows by (5/2) mu (1 + e) v_n / R.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/errors.h"
#include "common/scene.h"
#include "common/scene_schema.h"
#include "simulate/dem/contact/contact_laws.h"
#include "simulate/dem/contact_time_step.h"
#include "tests/simulate/dem/dem_test_support.h"

namespace fbmr::dem {
namespace {

constexpr double c_radius_m = 0.6e-3, c_density_kg_m3 = 900.0;

double sphereMass_kg() { return c_density_kg_m3 * 4.0 / 3.0 * M_PI * std::pow(c_radius_m, 3); }

DemConfig linearConfig(double dt, double restitution, double friction = 0.1) {
  DemConfig c = testing::paperConfig(dt, 0.0);
  c.particle.law = findContactLaw("linear_spring_dashpot", "test");
  c.particle.alphaN = 2.0 * contact::linearDampingRatio(restitution);
  c.particle.friction = friction;
  c.wall = c.particle;
  return c;
}

// Closed form of the head-on pair: zeta from e, omega_0 = sqrt(k_n / m*) with k_n = m* V^2 / delta_H^2
// computed here from the Hertz peak overlap (docs/physics.md 2.5) at V = 0.5 m/s.
struct LinearPair {
  double mStar_kg, kn_n_m, zeta;
  double contactTime_s() const { return M_PI / std::sqrt(kn_n_m / mStar_kg * (1.0 - zeta * zeta)); }
  double restitution() const { return std::exp(-M_PI * zeta / std::sqrt(1.0 - zeta * zeta)); }
};
LinearPair linearPair(double restitution) {
  const double mStar = 0.5 * sphereMass_kg(), Rstar = 0.5 * c_radius_m, V = 0.5;
  const double Estar = 1.2e8 / (2.0 * (1.0 - 0.33 * 0.33));
  const double deltaH = std::pow(15.0 * mStar * V * V / (16.0 * Estar * std::sqrt(Rstar)), 0.4);
  const double l = std::log(restitution);
  return {mStar, mStar * V * V / (deltaH * deltaH), -l / std::sqrt(M_PI * M_PI + l * l)};
}

struct HeadOn {
  double restitution = 0.0, contact_s = 0.0;
};

// Two spheres approaching along x at relative speed v; the contact time is read between the
// steps where the overlap changes sign, linearly interpolated.
HeadOn headOn(const DemConfig& c, double v) {
  const double r = c_radius_m, gap = 0.5 * 5.3 * v * c.timeStep_s;
  DemSystem sys(c, testing::makeState({{-(r + gap), 0, 0.05, 0.5 * v, 0, 0}, {r + gap, 0, 0.05, -0.5 * v, 0, 0}}));
  HeadOn out;
  double previousOverlap = -1.0, start_s = -1.0;
  for (int k = 0; k < 400000; ++k) {
    sys.step();
    const auto& s = sys.state();
    const double overlap = 2 * r - (s.position.x[1] - s.position.x[0]);
    const double t = s.time_s;
    if (previousOverlap <= 0 && overlap > 0) start_s = t - c.timeStep_s * overlap / (overlap - previousOverlap);
    if (start_s >= 0 && previousOverlap > 0 && overlap <= 0)
      out.contact_s = t - c.timeStep_s * overlap / (overlap - previousOverlap) - start_s;
    if (out.contact_s > 0 && overlap < -2 * gap) {
      out.restitution = (s.velocity.x[1] - s.velocity.x[0]) / v;
      return out;
    }
    previousOverlap = overlap;
  }
  ADD_FAILURE() << "head-on collision at v = " << v << " did not finish";
  return out;
}

TEST(ContactLaws, RegistryNamesAreTheSchemasChoicesAndTheDefaultIsHertzTsuji) {
  const KeySpec* spec = findKeySpec("contact.model");
  ASSERT_NE(spec, nullptr);
  const auto names = contactLawNames();
  ASSERT_EQ(spec->choices.size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(spec->choices[i], names[i]);
  EXPECT_EQ(contactLawName(ContactLawId{}), "hertz_tsuji");
  EXPECT_EQ(std::get<std::string>(*spec->fallback), "hertz_tsuji");
}

TEST(ContactLaws, UnknownNameIsOneLineWithTheChoices) {
  try {
    findContactLaw("hooke", "scene.toml: contact.model");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    EXPECT_NE(msg.find("contact.model = 'hooke'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("\"hertz_tsuji\", \"linear_spring_dashpot\""), std::string::npos) << msg;
  }
}

TEST(ContactLaws, SceneChoosesTheLawAndItsOwnKeys) {
  const std::string base = "[particles]\ncount = 1\n[contact]\n";
  const DemConfig hertz = DemConfig::fromScene(Scene::fromString(base + "normal_damping = 0.05\n", "s.toml"));
  EXPECT_EQ(contactLawName(hertz.particle.law), "hertz_tsuji");
  EXPECT_EQ(hertz.particle.alphaN, 0.05);
  const DemConfig linear = DemConfig::fromScene(Scene::fromString(
      base + "model = \"linear_spring_dashpot\"\nrestitution = 0.8\ncharacteristic_velocity_m_s = 1.5\n", "s.toml"));
  EXPECT_EQ(contactLawName(linear.particle.law), "linear_spring_dashpot");
  EXPECT_EQ(contactLawName(linear.wall.law), "linear_spring_dashpot") << "the walls use the same law";
  EXPECT_NEAR(impliedRestitution(linear.particle), 0.8, 1e-12);
  EXPECT_EQ(linear.wall.characteristicVelocity_m_s, 1.5);
  // A key of the linear law under Hertz would choose nothing: refused by name.
  try {
    DemConfig::fromScene(Scene::fromString(base + "restitution = 0.8\n", "s.toml"));
    FAIL() << "contact.restitution accepted under hertz_tsuji";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("s.toml: contact.restitution"), std::string::npos) << e.what();
  }
}

TEST(LinearSpringDashpot, HeadOnRestitutionAndDurationAreTheDampedOscillatorsAtAnySpeed) {
  const double restitution = 0.9;
  const LinearPair closed = linearPair(restitution);
  const double dt = closed.contactTime_s() / 2000.0;
  const DemConfig c = linearConfig(dt, restitution);
  EXPECT_NEAR(pairContactTime_s(c, c_radius_m, sphereMass_kg(), 2.0) / closed.contactTime_s(), 1.0, 1e-12)
      << "the law's own contact time is the closed form";
  for (double v : {0.1, 0.5, 2.0}) {
    const HeadOn o = headOn(c, v);
    EXPECT_NEAR(o.restitution, closed.restitution(), 2e-4) << "v = " << v;
    EXPECT_NEAR(o.contact_s / closed.contactTime_s(), 1.0, 2e-4) << "v = " << v << ", t_c = " << closed.contactTime_s();
  }
  // Undamped: e = 1 to the integrator's accuracy, never above.
  const HeadOn elastic = headOn(linearConfig(dt, 1.0), 0.5);
  EXPECT_NEAR(elastic.restitution, 1.0, 1e-4);
  EXPECT_LE(elastic.restitution, 1.0 + 1e-9);
}

TEST(LinearSpringDashpot, ObliqueImpactThatSlidesThroughoutMeetsTheCoulombLimit) {
  // Sliding throughout needs v_t / v_n > (7/2) mu (1 + e) = 0.665 here; v_t = v_n = 1 m/s.
  const double restitution = 0.9, mu = 0.1, vt = 1.0, vn = 1.0;
  const LinearPair closed = linearPair(restitution);
  const DemConfig c = linearConfig(closed.contactTime_s() / 2000.0, restitution, mu);
  const double r = c_radius_m, gap = 5.3 * vn * c.timeStep_s;
  DemSystem sys(c, testing::makeState({{0, 0, r + gap, vt, 0, -vn}}));
  bool touched = false;
  for (int k = 0; k < 400000; ++k) {
    sys.step();
    const auto& s = sys.state();
    touched = touched || s.position.z[0] < r;
    if (touched && s.position.z[0] > r + 2 * gap) break;
  }
  const auto& s = sys.state();
  ASSERT_TRUE(touched);
  // The normal impulse is m (1 + e') v_n with the measured e'; the tangential one mu times it, up to
  // the friction of the unclipped dashpot's brief attraction at the end (mu |F_n| then, ~0.2 %).
  const double eMeasured = s.velocity.z[0] / vn;
  EXPECT_NEAR(eMeasured, restitution, 2e-3) << "particle-wall: m* = m, the same e";
  EXPECT_NEAR(s.velocity.x[0], vt - mu * (1 + eMeasured) * vn, 1e-3);
  // Spin about y: the friction force -F x at the contact point (0, 0, -r) gives torque +r F about y.
  EXPECT_NEAR(s.angularVelocity.y[0] * r, 2.5 * mu * (1 + eMeasured) * vn, 1e-3);
}

}  // namespace
}  // namespace fbmr::dem
