// Drag laws (docs/physics.md 4.1, 4.2; hazards 7, 8, 25): tabulated Beetstra values, the Re = 0 limit,
// the normalisation at the reference state, the Gidaspow blend and the registry.
#include <gtest/gtest.h>

#include <cmath>

#include "common/errors.h"
#include "common/scene.h"
#include "simulate/fluid/drag/drag_registry.h"

namespace fbmr::fluid {
namespace {

// Air at 298.15 K, 1e5 Pa and the paper's particle (docs/physics.md 10).
constexpr double c_d = 1.2e-3, c_mu = 1.85e-5, c_rhoG = 1.1682;
constexpr double c_pi_ = 3.14159265358979323846;

TEST(Beetstra, ReproducesTheTableOfPhysicsMd41) {
  const double phis[] = {0.0, 0.1, 0.3, 0.5, 0.6};
  const double res[] = {0.0, 1.0, 10.0, 100.0, 1000.0};
  const double table[5][5] = {{1.0000, 1.0809, 1.6293, 5.2722, 30.788},
                              {2.4288, 2.4982, 3.2181, 8.5537, 47.745},
                              {7.0150, 7.0561, 8.2794, 19.688, 106.51},
                              {20.515, 20.539, 22.774, 50.413, 263.65},
                              {37.846, 37.865, 41.195, 89.789, 468.46}};
  for (int a = 0; a < 5; ++a)
    for (int b = 0; b < 5; ++b) {
      const double f = beetstraDrag(1.0 - phis[a], res[b]);
      // The table has five significant digits: 1e-4 relative (absolute below F = 1).
      EXPECT_NEAR(f, table[a][b], 1e-4 * std::max(1.0, table[a][b])) << "phi " << phis[a] << " Re " << res[b];
    }
}

TEST(Beetstra, ReturnsF0AtReZeroWithoutNaN) {
  for (double phi : {0.0, 0.1, 0.3, 0.5, 0.6}) {
    const double eps = 1.0 - phi;
    const double f0 = 10.0 * phi / (eps * eps) + eps * eps * (1.0 + 1.5 * std::sqrt(phi));
    EXPECT_TRUE(std::isfinite(beetstraDrag(eps, 0.0)));
    EXPECT_DOUBLE_EQ(beetstraDrag(eps, 0.0), f0) << "phi " << phi;
    EXPECT_DOUBLE_EQ(beetstraDrag(eps, 1e-12), f0);
    // Continuous across the guard: just above it the inertial term is negligible.
    EXPECT_NEAR(beetstraDrag(eps, 2e-10), f0, 1e-9 * f0);
    EXPECT_NEAR(beetstraDrag(eps, 1e-6), f0, 1e-4 * f0);
  }
}

TEST(DragNormalisation, ReferenceStateOfHazard8) {
  // eps = 0.4, U = 0.3 m/s superficial, particle at rest: docs/physics.md 4.1 quotes Re = 22.79,
  // F = 49.24, beta = 2727, F_d = 3.084e-6 N. Those four are mutually consistent only to
  // ~0.15 % (3 pi mu d F U with F = 49.24 is 3.091e-6 N), so the tolerance is 0.3 %.
  const DragInput in{c_d, 0.4, 0.3, c_rhoG, c_mu};
  const double re = superficialReynolds(in), f = beetstraDrag(0.4, re);
  const double fd = dragForce_N(&beetstraDrag, in), beta = momentumExchange_kg_m3_s(&beetstraDrag, in);
  EXPECT_NEAR(re, 22.79, 0.003 * 22.79);
  EXPECT_NEAR(f, 49.24, 0.003 * 49.24);
  EXPECT_NEAR(fd, 3.084e-6, 0.003 * 3.084e-6);
  EXPECT_NEAR(beta, 2727.0, 0.003 * 2727.0);
  // F_d = beta V_p (u - v)/(1 - eps), with u - v = U/eps (docs/physics.md 4.1).
  const double vp = c_pi_ * c_d * c_d * c_d / 6.0;
  EXPECT_NEAR(fd, beta * vp * (0.3 / 0.4) / 0.6, 1e-12 * fd);
  // The factor multiplying (u - v) is 3 pi mu d eps F.
  EXPECT_NEAR(dragFactor_kg_s(&beetstraDrag, in) * 0.3 / 0.4, fd, 1e-12 * fd);
  // Just below U_mf: eps times the buoyant weight is 3.191e-6 N.
  const double buoyantWeight = (900.0 - c_rhoG) * vp * 9.81;
  EXPECT_NEAR(0.4 * buoyantWeight, 3.191e-6, 0.002 * 3.191e-6);
  EXPECT_LT(fd, 0.4 * buoyantWeight);
}

TEST(DragNormalisation, CommonErrorsOfHazard8AreFarOutsideTheTolerance) {
  const DragInput in{c_d, 0.4, 0.3, c_rhoG, c_mu};
  const double fd = dragForce_N(&beetstraDrag, in);
  // Interstitial Re (rho |u - v| d / mu = Re / eps) instead of superficial.
  const double reInterstitial = superficialReynolds(in) / 0.4;
  const double fdInterstitialRe = 3.0 * c_pi_ * c_mu * c_d * beetstraDrag(0.4, reInterstitial) * 0.3;
  EXPECT_GT(std::fabs(fdInterstitialRe / fd - 1.0), 0.2);
  // Missing eps: 3 pi mu d F (u - v) with u - v = U / eps.
  const double fdMissingEps = fd / 0.4;
  EXPECT_GT(std::fabs(fdMissingEps / fd - 1.0), 1.0);
}

TEST(Ergun, ReferenceStateBetaOfPhysicsMd42) {
  // docs/physics.md 4.2: beta = 2497 (same 0.15 % caveat as the Beetstra reference state).
  const DragInput in{c_d, 0.4, 0.3, c_rhoG, c_mu};
  EXPECT_NEAR(momentumExchange_kg_m3_s(&ergunDrag, in), 2497.0, 0.003 * 2497.0);
  // And it is the Ergun equation in beta form.
  const double slip = 0.3 / 0.4;
  const double beta = 150.0 * 0.36 * c_mu / (0.4 * c_d * c_d) + 1.75 * 0.6 * c_rhoG * slip / c_d;
  EXPECT_NEAR(momentumExchange_kg_m3_s(&ergunDrag, in), beta, 1e-12 * beta);
}

TEST(WenYu, IsSchillerNaumannAtUnitVoidageAndTheGidaspowBetaElsewhere) {
  for (double re : {0.0, 1.0, 10.0, 100.0, 999.0})
    EXPECT_NEAR(wenYuDrag(1.0, re), 1.0 + 0.15 * std::pow(re, 0.687), 1e-12 * (1.0 + re));
  EXPECT_NEAR(wenYuDrag(1.0, 2000.0), 0.44 * 2000.0 / 24.0, 1e-12);
  const DragInput in{c_d, 0.85, 0.5, c_rhoG, c_mu};
  const double slip = 0.5 / 0.85, re = superficialReynolds(in);
  const double cd = 24.0 / re * (1.0 + 0.15 * std::pow(re, 0.687));
  const double beta = 0.75 * cd * 0.85 * 0.15 * c_rhoG * slip * std::pow(0.85, -2.65) / c_d;
  EXPECT_NEAR(momentumExchange_kg_m3_s(&wenYuDrag, in), beta, 1e-12 * beta);
}

TEST(Gidaspow, BlendIsPureErgunBelowAndPureWenYuAboveTheWindow) {
  for (double re : {0.5, 20.0, 300.0}) {
    EXPECT_EQ(gidaspowBlendedDrag(0.4, re), ergunDrag(0.4, re));
    EXPECT_EQ(gidaspowBlendedDrag(0.78, re), ergunDrag(0.78, re));
    EXPECT_EQ(gidaspowBlendedDrag(0.82, re), wenYuDrag(0.82, re));
    EXPECT_EQ(gidaspowBlendedDrag(0.95, re), wenYuDrag(0.95, re));
    EXPECT_NEAR(gidaspowBlendedDrag(0.8, re), 0.5 * (ergunDrag(0.8, re) + wenYuDrag(0.8, re)), 1e-12);
  }
}

TEST(Gidaspow, BlendIsContinuousAcross08WhereTheSwitchJumps) {
  // Hazard 25: the hard switch jumps by several percent at eps = 0.8; the blend has no jump:
  // the largest change between samples shrinks in proportion to the sample spacing.
  for (double re : {1.0, 20.0, 300.0}) {
    const double jump = std::fabs(wenYuDrag(0.8, re) / ergunDrag(0.8, re) - 1.0);
    EXPECT_GT(jump, 0.01) << "Re " << re;
    double maxStep[2] = {0.0, 0.0};
    for (int pass = 0; pass < 2; ++pass) {
      const double h = pass == 0 ? 1e-5 : 5e-6;
      for (double eps = 0.75; eps < 0.85; eps += h)
        maxStep[pass] =
            std::max(maxStep[pass], std::fabs(gidaspowBlendedDrag(eps + h, re) - gidaspowBlendedDrag(eps, re)) /
                                        gidaspowBlendedDrag(eps, re));
    }
    EXPECT_LT(maxStep[0], 0.05 * jump) << "Re " << re;
    EXPECT_NEAR(maxStep[1] / maxStep[0], 0.5, 0.05) << "Re " << re;
  }
}

TEST(Registry, NamesTheThreeLawsOfTheSceneSchema) {
  EXPECT_EQ(dragLaws().size(), 3u);
  EXPECT_EQ(findDragLaw("beetstra").coefficient, &beetstraDrag);
  EXPECT_EQ(findDragLaw("wen_yu").coefficient, &wenYuDrag);
  EXPECT_EQ(findDragLaw("ergun_wen_yu").coefficient, &gidaspowBlendedDrag);
  for (const auto& [name, law] : dragLaws()) {
    EXPECT_EQ(name, law.name);
    const Scene scene = Scene::fromString("[fluid]\ndrag = \"" + name + "\"\n", "drag.toml");
    EXPECT_EQ(dragLawFromScene(scene).name, name);
  }
  EXPECT_EQ(dragLawFromScene(Scene::fromString("[fluid]\n", "drag.toml")).name, "beetstra");
  try {
    findDragLaw("stokes");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("stokes"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("beetstra, ergun_wen_yu, wen_yu"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fbmr::fluid
