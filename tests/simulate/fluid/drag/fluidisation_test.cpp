// Closed-form bed balances of the drag laws (docs/physics.md 4.3, 9; hazards 9, 10, 26): minimum
// fluidisation velocity, fixed-bed pressure drop, single-particle terminal velocity.
#include <gtest/gtest.h>

#include <cmath>

#include "simulate/fluid/drag/fluidisation.h"
#include "simulate/fluid/gas_properties.h"

namespace fbmr::fluid {
namespace {

// The paper's particles in air at 298.15 K and 1e5 Pa, the gas density from the ideal-gas law.
BedMaterial paperBed() {
  BedMaterial m;
  m.gasDensity_kg_m3 = GasProperties{}.initialDensity_kg_m3();
  return m;
}

double particleVolume() { return 3.14159265358979323846 * 1.2e-3 * 1.2e-3 * 1.2e-3 / 6.0; }

TEST(MinimumFluidisation, BeetstraErgunAndWenYuCorrelationAtVoidage040) {
  const BedMaterial m = paperBed();
  // docs/physics.md 4.3 table: 0.308 / 0.329 / 0.309 m/s, three significant digits.
  EXPECT_NEAR(minimumFluidisationVelocity_m_s(findDragLaw("beetstra"), m, 0.40), 0.308, 0.0005);
  EXPECT_NEAR(minimumFluidisationVelocity_m_s(findDragLaw("ergun_wen_yu"), m, 0.40), 0.329, 0.0005);
  // 0.309 is the Wen & Yu (1966) U_mf correlation (Ar = 52 009 here; docs/physics.md quotes 52 243).
  EXPECT_NEAR(wenYuCorrelationUmf_m_s(m), 0.309, 0.001);
}

TEST(MinimumFluidisation, WenYuDragLawBalanceIsNotTheCorrelation) {
  // The Wen-Yu DRAG LAW (beta with eps^-2.65) applied at eps = 0.4 gives 44 % more beta than
  // Ergun and U_mf = 0.2518 m/s, not the correlation's 0.309 (a dilute-phase law used in a packed bed).
  const BedMaterial m = paperBed();
  const double u = minimumFluidisationVelocity_m_s(findDragLaw("wen_yu"), m, 0.40);
  EXPECT_NEAR(u, 0.2518, 0.0005);
  // The solver's answer satisfies the balance F_d = eps (rho_p - rho_g) V_p g.
  const double target = 0.40 * (m.particleDensity_kg_m3 - m.gasDensity_kg_m3) * particleVolume() * m.gravity_m_s2;
  EXPECT_NEAR(fixedBedDragForce_N(findDragLaw("wen_yu"), m, 0.40, u), target, 1e-10 * target);
}

TEST(MinimumFluidisation, BeetstraSensitivityToThePacking) {
  // docs/physics.md 4.3: 0.230, 0.267, 0.308, 0.352, 0.425 m/s at eps = 0.36 .. 0.45.
  const BedMaterial m = paperBed();
  const double eps[] = {0.36, 0.38, 0.40, 0.42, 0.45}, expected[] = {0.230, 0.267, 0.308, 0.352, 0.425};
  for (int k = 0; k < 5; ++k)
    EXPECT_NEAR(minimumFluidisationVelocity_m_s(findDragLaw("beetstra"), m, eps[k]), expected[k], 0.0011)
        << "eps " << eps[k];
}

TEST(MinimumFluidisation, ForcesPerParticleAtUmf) {
  // docs/physics.md 4.3: F_d = 3.19e-6 N and F_grad p = (1 - eps)(rho_p - rho_g) V_p g = 4.79e-6 N.
  const BedMaterial m = paperBed();
  const DragLaw& law = findDragLaw("beetstra");
  const double u = minimumFluidisationVelocity_m_s(law, m, 0.40);
  EXPECT_NEAR(fixedBedDragForce_N(law, m, 0.40, u), 3.19e-6, 0.005e-6);
  EXPECT_NEAR(0.60 * (m.particleDensity_kg_m3 - m.gasDensity_kg_m3) * particleVolume() * m.gravity_m_s2, 4.79e-6,
              0.005e-6);
  // Re_mf = 23.4 (superficial).
  EXPECT_NEAR(m.gasDensity_kg_m3 * u * m.particleDiameter_m / m.viscosity_pa_s, 23.4, 0.1);
}

TEST(FixedBed, PressureDropTableOfPhysicsMd43) {
  const BedMaterial m = paperBed();
  const double u[] = {0.05, 0.10, 0.15, 0.20, 0.25, 0.30};
  const double beetstra[] = {19.9, 41.4, 65.5, 92.3, 121.6, 153.4};
  const double ergun[] = {17.4, 37.2, 59.5, 84.1, 111.1, 140.5};
  for (int k = 0; k < 6; ++k) {
    const double b = fixedBedPressureDrop_pa(findDragLaw("beetstra"), m, 0.40, u[k], 0.030);
    const double e = fixedBedPressureDrop_pa(findDragLaw("ergun_wen_yu"), m, 0.40, u[k], 0.030);
    EXPECT_NEAR(b, beetstra[k], 0.005 * beetstra[k]) << "U " << u[k];
    EXPECT_NEAR(e, ergun[k], 0.005 * ergun[k]) << "U " << u[k];
  }
}

TEST(FixedBed, PressureDropAtUmfIsTheBuoyantBedWeight) {
  // At U_mf the frictional pressure drop over 30 mm equals (1 - eps)(rho_p - rho_g) g H.
  const BedMaterial m = paperBed();
  const DragLaw& law = findDragLaw("beetstra");
  const double u = minimumFluidisationVelocity_m_s(law, m, 0.40);
  const double weight = 0.60 * (m.particleDensity_kg_m3 - m.gasDensity_kg_m3) * m.gravity_m_s2 * 0.030;
  EXPECT_NEAR(fixedBedPressureDrop_pa(law, m, 0.40, u, 0.030), weight, 1e-9 * weight);
  EXPECT_NEAR(weight, 158.7, 0.1);
}

TEST(TerminalVelocity, SingleParticleForceBalanceOfHazard26) {
  // docs/physics.md 9: 3.55 m/s with Beetstra at phi -> 0; 4.27 m/s with Schiller-Naumann (= wen_yu
  // and ergun_wen_yu at eps = 1); computed here with the buoyant weight: 3.5498 and 4.2636 m/s.
  const BedMaterial m = paperBed();
  const double vBeetstra = terminalVelocity_m_s(findDragLaw("beetstra"), m);
  EXPECT_NEAR(vBeetstra, 3.55, 0.005);
  EXPECT_NEAR(terminalVelocity_m_s(findDragLaw("wen_yu"), m), 4.27, 0.01);
  EXPECT_NEAR(terminalVelocity_m_s(findDragLaw("ergun_wen_yu"), m), 4.27, 0.01);
  // Direct balance: drag at v_t equals the buoyant weight.
  const double w = (m.particleDensity_kg_m3 - m.gasDensity_kg_m3) * particleVolume() * m.gravity_m_s2;
  EXPECT_NEAR(fixedBedDragForce_N(findDragLaw("beetstra"), m, 1.0, vBeetstra), w, 1e-10 * w);
}

}  // namespace
}  // namespace fbmr::fluid
