// Closed-form fixed-bed and single-particle balances of a drag law (docs/physics.md 4.3, 9, hazard 26):
// the numbers a gas solver must reproduce, computed from the law alone.
#pragma once

#include "simulate/fluid/drag/drag_registry.h"

namespace fbmr::fluid {

// Particles and gas of a bed, SI units.
struct BedMaterial {
  double particleDiameter_m = 1.2e-3;
  double particleDensity_kg_m3 = 900.0;
  double gasDensity_kg_m3 = 1.168;
  double viscosity_pa_s = 1.85e-5;
  double gravity_m_s2 = 9.81;
};

// Drag on one particle at rest in a bed of voidage eps with superficial gas velocity U (N):
// F_d = 3 pi mu d F(eps, Re) U with Re = rho_g U d / mu (docs/physics.md 4.1; U = eps u).
double fixedBedDragForce_N(const DragLaw& law, const BedMaterial& m, double voidage, double superficial_m_s) noexcept;

// Frictional pressure drop across a fixed bed of height H (Pa), docs/physics.md 4.3:
//   -dp/dz - rho_g g = beta U / eps^2,  Delta P = H beta U / eps^2.
double fixedBedPressureDrop_pa(const DragLaw& law, const BedMaterial& m, double voidage, double superficial_m_s,
                               double bedHeight_m) noexcept;

// Minimum fluidisation velocity (m/s), docs/physics.md 4.3: the U at which the drag on a particle
// balances eps times its buoyant weight, F_d = eps (rho_p - rho_g) V_p g (equivalently
// beta U/eps^2 = (1 - eps)(rho_p - rho_g) g). Solved by bisection to 1e-12 relative.
double minimumFluidisationVelocity_m_s(const DragLaw& law, const BedMaterial& m, double voidage);

// Terminal velocity of a single particle in still gas (m/s), hazard 26: the slip at which the
// drag at eps = 1 balances the buoyant weight (rho_p - rho_g) V_p g.
double terminalVelocity_m_s(const DragLaw& law, const BedMaterial& m);

// The Wen & Yu (1966) minimum-fluidisation CORRELATION (not the Wen-Yu drag law):
//   Re_mf = sqrt(33.7^2 + 0.0408 Ar) - 33.7,  Ar = rho_g (rho_p - rho_g) g d^3 / mu^2,
//   U_mf = Re_mf mu / (rho_g d)   (m/s), docs/physics.md 4.3 table.
double wenYuCorrelationUmf_m_s(const BedMaterial& m) noexcept;

}  // namespace fbmr::fluid
