// Unit tests of simulate/kinematic/kinematic_field.cpp: the analytic fields, their displacements,
// and KinematicMotion's placement, periodic wrap, determinism and size distribution.
#include "simulate/kinematic/kinematic_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/errors.h"
#include "common/scene.h"
#include "tests/support/choice_names.h"

namespace fbmr {
namespace {

constexpr double c_pi = 3.14159265358979323846;
constexpr double c_R = 0.022;  // m
constexpr double c_T = 0.06;   // s
using K = KinematicFieldKind;

TEST(KinematicVelocity, Plug) {
  for (double r : {0.0, 0.01, c_R})
    for (double t : {0.0, 0.37, 12.0}) {
      EXPECT_EQ(kinematicVelocity(K::plug, 0.1, r, c_R, t, c_T), 0.1);
      EXPECT_NEAR(kinematicDisplacement(K::plug, 0.1, r, c_R, t, c_T), 0.1 * t, 1e-15);
    }
}

TEST(KinematicVelocity, Rest) {
  EXPECT_EQ(kinematicVelocity(K::rest, 0.1, 0.01, c_R, 3.0, c_T), 0.0);
  EXPECT_EQ(kinematicDisplacement(K::rest, 0.1, 0.01, c_R, 3.0, c_T), 0.0);
}

TEST(KinematicVelocity, GulfStreamProfile) {
  const double V = 0.2;
  EXPECT_NEAR(kinematicVelocity(K::gulfStream, V, 0.0, c_R, 0.0, c_T), V, 1e-15) << "centre line";
  EXPECT_NEAR(kinematicVelocity(K::gulfStream, V, c_R, c_R, 0.0, c_T), -V, 1e-15) << "wall";
  EXPECT_NEAR(kinematicVelocity(K::gulfStream, V, c_R / std::sqrt(2.0), c_R, 0.0, c_T), 0.0, 1e-15)
      << "zero at r = R / sqrt 2";
  EXPECT_NEAR(kinematicVelocity(K::gulfStream, V, 0.5 * c_R, c_R, 1.0, c_T), 0.5 * V, 1e-15);
  EXPECT_NEAR(kinematicDisplacement(K::gulfStream, V, 0.5 * c_R, c_R, 0.3, c_T), 0.5 * V * 0.3, 1e-15);
}

TEST(KinematicVelocity, GulfStreamHasZeroNetFlux) {
  // (1 / pi R^2) * integral_0^R v(r) 2 pi r dr = 0, by the midpoint rule (exact to O(h^2)).
  const double V = 0.3;
  const int n = 20000;
  const double h = c_R / n;
  double flux = 0.0;
  for (int i = 0; i < n; ++i) {
    const double r = (i + 0.5) * h;
    flux += kinematicVelocity(K::gulfStream, V, r, c_R, 0.0, c_T) * 2.0 * c_pi * r * h;
  }
  const double mean = flux / (c_pi * c_R * c_R);
  EXPECT_NEAR(mean, 0.0, 1e-8 * V) << "area-weighted mean velocity over the disk";
}

TEST(KinematicVelocity, PulsedIsASineAndItsDisplacementIsTheIntegral) {
  const double V = 0.25;
  EXPECT_NEAR(kinematicVelocity(K::pulsed, V, 0.0, c_R, 0.0, c_T), 0.0, 1e-15);
  EXPECT_NEAR(kinematicVelocity(K::pulsed, V, 0.0, c_R, c_T / 4, c_T), V, 1e-15);
  EXPECT_NEAR(kinematicVelocity(K::pulsed, V, 0.01, c_R, 3 * c_T / 4, c_T), -V, 1e-15);
  EXPECT_NEAR(kinematicDisplacement(K::pulsed, V, 0.0, c_R, c_T, c_T), 0.0, 1e-15) << "no net motion per period";
  for (double t : {0.004, 0.013, 0.03, 0.047, 0.1, 0.2345}) {
    // Simpson's rule on [0, t] with 2000 intervals: error ~ (t^5 / n^4) * max|v''''| << 1e-12 m.
    const int n = 2000;
    const double h = t / n;
    double s = 0.0;
    for (int i = 0; i <= n; ++i) {
      const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
      s += w * kinematicVelocity(K::pulsed, V, 0.0, c_R, i * h, c_T);
    }
    const double integral = s * h / 3.0;
    EXPECT_NEAR(kinematicDisplacement(K::pulsed, V, 0.0, c_R, t, c_T), integral, 1e-12) << "t = " << t;
  }
}

KinematicConfig config(K field, double V, std::size_t count) {
  KinematicConfig c;
  c.field = field;
  c.velocity_m_s = V;
  c.count = count;
  return c;
}

struct State {
  std::vector<double> position, velocity;
};

State evaluate(const KinematicMotion& m, double t) {
  State s{std::vector<double>(3 * m.count()), std::vector<double>(3 * m.count())};
  m.evaluate(t, s.position, s.velocity);
  return s;
}

void expectInsideBed(const KinematicMotion& m, const KinematicConfig& c, const State& s, double t) {
  for (std::size_t i = 0; i < m.count(); ++i) {
    const double x = s.position[3 * i], y = s.position[3 * i + 1], z = s.position[3 * i + 2];
    ASSERT_LE(std::hypot(x, y), c.bedRadius_m - m.radius()[i] + 1e-15) << "particle " << i << " at t = " << t;
    ASSERT_GE(z, 0.0) << "particle " << i << " at t = " << t;
    ASSERT_LT(z, c.bedHeight_m) << "particle " << i << " at t = " << t;
  }
}

TEST(KinematicMotion, PlacesParticlesInsideTheBed) {
  const KinematicConfig c = config(K::gulfStream, 0.1, 20000);
  const KinematicMotion m(c);
  ASSERT_EQ(m.count(), 20000u);
  const State s = evaluate(m, 0.0);
  expectInsideBed(m, c, s, 0.0);
  // Uniform over the disk and the height: mean z ~ H/2, mean r^2 ~ (R - a)^2 / 2.
  double zSum = 0, r2Sum = 0;
  for (std::size_t i = 0; i < m.count(); ++i) {
    zSum += s.position[3 * i + 2];
    r2Sum += s.position[3 * i] * s.position[3 * i] + s.position[3 * i + 1] * s.position[3 * i + 1];
  }
  const double rMax = c.bedRadius_m - 0.6e-3;
  EXPECT_NEAR(zSum / m.count(), c.bedHeight_m / 2, 5 * c.bedHeight_m / std::sqrt(12.0 * m.count()));
  EXPECT_NEAR(r2Sum / m.count(), rMax * rMax / 2, 5 * rMax * rMax / std::sqrt(12.0 * m.count()));
  for (std::size_t i = 0; i < m.count(); ++i) {
    const double r = std::hypot(s.position[3 * i], s.position[3 * i + 1]);
    ASSERT_EQ(s.velocity[3 * i], 0.0);
    ASSERT_EQ(s.velocity[3 * i + 1], 0.0);
    ASSERT_NEAR(s.velocity[3 * i + 2], kinematicVelocity(K::gulfStream, 0.1, r, c.bedRadius_m, 0.0, c.period_s), 1e-15);
  }
}

TEST(KinematicMotion, PeriodicWrapKeepsZInTheBed) {
  for (const auto& [field, V] : {std::pair{K::plug, -0.37}, std::pair{K::plug, 0.9}, std::pair{K::gulfStream, -0.5},
                                 std::pair{K::pulsed, -0.3}}) {
    const KinematicConfig c = config(field, V, 2000);
    const KinematicMotion m(c);
    for (double t : {0.0123, 1.0, 37.77, 1000.5}) {
      SCOPED_TRACE("field " + std::to_string(static_cast<int>(field)) + ", V = " + std::to_string(V));
      expectInsideBed(m, c, evaluate(m, t), t);
    }
  }
}

TEST(KinematicMotion, PlugMotionIsRigidTranslationModuloH) {
  const KinematicConfig c = config(K::plug, -0.05, 500);
  const KinematicMotion m(c);
  const State a = evaluate(m, 0.0), b = evaluate(m, 0.2);  // moved by -0.01 m
  for (std::size_t i = 0; i < m.count(); ++i) {
    EXPECT_EQ(b.position[3 * i], a.position[3 * i]);
    EXPECT_EQ(b.position[3 * i + 1], a.position[3 * i + 1]);
    double expected = a.position[3 * i + 2] - 0.01;
    if (expected < 0) expected += c.bedHeight_m;
    ASSERT_NEAR(b.position[3 * i + 2], expected, 1e-15) << "particle " << i;
  }
}

TEST(KinematicMotion, SameSeedSamePositions) {
  KinematicConfig c = config(K::plug, 0.1, 1000);
  c.diameterSpread = 0.1;
  const State a = evaluate(KinematicMotion(c), 0.5), b = evaluate(KinematicMotion(c), 0.5);
  EXPECT_EQ(a.position, b.position);
  EXPECT_EQ(KinematicMotion(c).radius()[7], KinematicMotion(c).radius()[7]);
  c.seed = 2;
  const State d = evaluate(KinematicMotion(c), 0.5);
  std::size_t same = 0;
  for (std::size_t i = 0; i < a.position.size(); ++i) same += a.position[i] == d.position[i];
  EXPECT_EQ(same, 0u) << "another seed places every particle elsewhere";
}

TEST(KinematicMotion, MonodisperseByDefault) {
  const KinematicMotion m(config(K::rest, 0.0, 100));
  for (double r : m.radius()) ASSERT_EQ(r, 0.6e-3);
}

TEST(KinematicMotion, DiameterSpreadGivesTheRequestedRelativeStdDev) {
  KinematicConfig c = config(K::rest, 0.0, 20000);
  c.diameterSpread = 0.1;
  const KinematicMotion m(c);
  double sum = 0, sumSq = 0;
  for (double r : m.radius()) {
    sum += 2 * r;
    sumSq += 4 * r * r;
  }
  const double n = static_cast<double>(m.count());
  const double mean = sum / n, sd = std::sqrt(sumSq / n - mean * mean);
  // Standard errors: mean 0.1 d / sqrt(n) = 7e-4 d, relative std-dev 0.1 / sqrt(2n) = 5e-4.
  EXPECT_NEAR(mean / c.diameter_m, 1.0, 5 * 0.1 / std::sqrt(n));
  EXPECT_NEAR(sd / mean, 0.1, 5 * 0.1 / std::sqrt(2 * n));
  for (double r : m.radius()) {
    ASSERT_GE(2 * r, c.diameter_m * (1 - 4 * 0.1) * (1 - 1e-12)) << "truncated at 4 sigma";
    ASSERT_LE(2 * r, c.diameter_m * (1 + 4 * 0.1) * (1 + 1e-12)) << "truncated at 4 sigma";
  }
}

TEST(KinematicConfig, FromScene) {
  const Scene s = Scene::fromString(
      "[bed]\ndiameter_m = 0.04\n[particles]\ncount = 12\nseed = 5\n"
      "[motion]\nkind = \"kinematic\"\nfield = \"gulf_stream\"\nvelocity_m_s = -0.2\nbed_height_m = 0.02\n",
      "k.toml");
  const KinematicConfig c = KinematicConfig::fromScene(s);
  EXPECT_EQ(c.field, K::gulfStream);
  EXPECT_EQ(c.velocity_m_s, -0.2);
  EXPECT_EQ(c.bedRadius_m, 0.02);
  EXPECT_EQ(c.bedHeight_m, 0.02);
  EXPECT_EQ(c.count, 12u);
  EXPECT_EQ(c.seed, 5u);
  try {
    (void)KinematicConfig::fromScene(
        Scene::fromString("[bed]\nheight_m = 0.01\n[particles]\ncount = 1\n[motion]\nbed_height_m = 0.02\n", "k.toml"));
    ADD_FAILURE() << "expected an InputError: motion.bed_height_m above bed.height_m";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("k.toml: motion.bed_height_m"), std::string::npos) << e.what();
  }
}

TEST(KinematicConfig, FieldNamesAreTheSchemasChoices) {
  ::fbmr::testing::expectSchemaChoices(c_kinematicFieldNames, "motion.field");
}

}  // namespace
}  // namespace fbmr
