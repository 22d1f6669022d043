#include "simulate/fluid/drag/drag_laws.h"

#include <cmath>

#include "common/constants.h"

namespace fbmr::fluid {

double beetstraDrag(double voidage, double reynolds) noexcept {
  const double eps = voidage, phi = 1.0 - voidage, eps2 = eps * eps;
  const double f0 = 10.0 * phi / eps2 + eps2 * (1.0 + 1.5 * std::sqrt(phi));
  if (reynolds < c_beetstraStokesLimitRe) return f0;
  // The powers through one logarithm and two exponentials (three pow calls cost twice as much;
  // this is the coupling's hottest law): Re^-0.343 and 10^(3 phi) Re^-(1 + 4 phi)/2.
  constexpr double c_ln10 = 2.302585092994045684;
  const double lnRe = std::log(reynolds);
  const double numerator = 1.0 / eps + 3.0 * phi * eps + 8.4 * std::exp(-0.343 * lnRe);
  const double denominator = 1.0 + std::exp(3.0 * phi * c_ln10 - 0.5 * (1.0 + 4.0 * phi) * lnRe);
  return f0 + 0.413 * reynolds / (24.0 * eps2) * numerator / denominator;
}

double ergunDrag(double voidage, double reynolds) noexcept {
  const double eps2 = voidage * voidage, phi = 1.0 - voidage;
  return (150.0 / 18.0) * phi / eps2 + (1.75 / 18.0) * reynolds / eps2;
}

double wenYuDrag(double voidage, double reynolds) noexcept {
  // C_D Re / 24 = 1 + 0.15 Re^0.687 below Re = 1000, 0.44 Re / 24 above.
  const double cdRe24 = reynolds < 1000.0 ? 1.0 + 0.15 * std::pow(reynolds, 0.687) : 0.44 * reynolds / 24.0;
  return cdRe24 * std::pow(voidage, -3.65);
}

double gidaspowBlendWeight(double voidage) noexcept {
  const double t = (voidage - (c_gidaspowBlendCentre - c_gidaspowBlendHalfWidth)) / (2.0 * c_gidaspowBlendHalfWidth);
  if (t <= 0.0) return 0.0;
  if (t >= 1.0) return 1.0;
  return t * t * (3.0 - 2.0 * t);
}

double gidaspowBlendedDrag(double voidage, double reynolds) noexcept {
  const double w = gidaspowBlendWeight(voidage);
  if (w == 0.0) return ergunDrag(voidage, reynolds);
  if (w == 1.0) return wenYuDrag(voidage, reynolds);
  return (1.0 - w) * ergunDrag(voidage, reynolds) + w * wenYuDrag(voidage, reynolds);
}

double superficialReynolds(const DragInput& in) noexcept {
  return in.gasDensity_kg_m3 * std::fabs(in.superficialSlip_m_s) * in.diameter_m / in.viscosity_pa_s;
}

double dragForce_N(DragCoefficientFn law, const DragInput& in) noexcept {
  const double f = law(in.voidage, superficialReynolds(in));
  return 3.0 * c_pi * in.viscosity_pa_s * in.diameter_m * f * std::fabs(in.superficialSlip_m_s);
}

double dragFactor_kg_s(DragCoefficientFn law, const DragInput& in) noexcept {
  const double f = law(in.voidage, superficialReynolds(in));
  return 3.0 * c_pi * in.viscosity_pa_s * in.diameter_m * in.voidage * f;
}

double momentumExchange_kg_m3_s(DragCoefficientFn law, const DragInput& in) noexcept {
  const double f = law(in.voidage, superficialReynolds(in));
  return 18.0 * in.viscosity_pa_s * in.voidage * (1.0 - in.voidage) * f / (in.diameter_m * in.diameter_m);
}

}  // namespace fbmr::fluid
