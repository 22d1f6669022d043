#include "simulate/fluid/drag/fluidisation.h"

#include <cmath>
#include <functional>
#include <string>

#include "common/constants.h"
#include "common/errors.h"

namespace fbmr::fluid {
namespace {

double particleVolume_m3(const BedMaterial& m) noexcept {
  return c_pi * m.particleDiameter_m * m.particleDiameter_m * m.particleDiameter_m / 6.0;
}

double buoyantWeight_N(const BedMaterial& m) noexcept {
  return (m.particleDensity_kg_m3 - m.gasDensity_kg_m3) * particleVolume_m3(m) * m.gravity_m_s2;
}

// The U > 0 at which the increasing function force(U) reaches target (bisection).
double solveIncreasing(const std::function<double(double)>& force, double target, const std::string& what) {
  double lo = 0.0, hi = 1e-3;
  int doublings = 0;
  while (force(hi) < target) {
    lo = hi;
    hi *= 2.0;
    if (++doublings > 80) throw InputError(what + ": no velocity up to 1e21 m/s balances the weight");
  }
  for (int k = 0; k < 200 && hi - lo > 1e-12 * hi; ++k) {
    const double mid = 0.5 * (lo + hi);
    (force(mid) < target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double fixedBedDragForce_N(const DragLaw& law, const BedMaterial& m, double voidage, double superficial_m_s) noexcept {
  const DragInput in{m.particleDiameter_m, voidage, superficial_m_s, m.gasDensity_kg_m3, m.viscosity_pa_s};
  return dragForce_N(law.coefficient, in);
}

double fixedBedPressureDrop_pa(const DragLaw& law, const BedMaterial& m, double voidage, double superficial_m_s,
                               double bedHeight_m) noexcept {
  const DragInput in{m.particleDiameter_m, voidage, superficial_m_s, m.gasDensity_kg_m3, m.viscosity_pa_s};
  const double beta = momentumExchange_kg_m3_s(law.coefficient, in);
  return bedHeight_m * beta * superficial_m_s / (voidage * voidage);
}

double minimumFluidisationVelocity_m_s(const DragLaw& law, const BedMaterial& m, double voidage) {
  const double target = voidage * buoyantWeight_N(m);
  return solveIncreasing([&](double u) { return fixedBedDragForce_N(law, m, voidage, u); }, target,
                         "minimum fluidisation velocity with drag law " + std::string(law.name));
}

double terminalVelocity_m_s(const DragLaw& law, const BedMaterial& m) {
  return solveIncreasing([&](double u) { return fixedBedDragForce_N(law, m, 1.0, u); }, buoyantWeight_N(m),
                         "terminal velocity with drag law " + std::string(law.name));
}

double wenYuCorrelationUmf_m_s(const BedMaterial& m) noexcept {
  const double d = m.particleDiameter_m, mu = m.viscosity_pa_s, rho = m.gasDensity_kg_m3;
  const double archimedes = rho * (m.particleDensity_kg_m3 - rho) * m.gravity_m_s2 * d * d * d / (mu * mu);
  const double reMf = std::sqrt(33.7 * 33.7 + 0.0408 * archimedes) - 33.7;
  return reMf * mu / (rho * d);
}

}  // namespace fbmr::fluid
