// Fluid-particle drag laws (docs/physics.md 4.1, 4.2), as small stateless functions of plain inputs.
//
// Normalisation (docs/physics.md 4.1, the same for every law here):
//   Re    = eps rho_g |u - v| d / mu         superficial-slip particle Reynolds number
//   F     = F_d / (3 pi mu d eps |u - v|)    drag made dimensionless by Stokes drag at the
//                                            superficial slip U_s = eps |u - v|
//   F_d   = 3 pi mu d eps F (u - v)          force on one particle (N), EXCLUDING -V_p grad p
//   beta  = 18 mu eps (1 - eps) F / d^2      model-A momentum-exchange coefficient (kg m^-3 s^-1)
// Hazard 8's common errors are the interstitial Re, a missing eps in F_d and an F that already
// contains the pressure-gradient part: every law below returns the model-A F of this convention.
//
// Each law takes the voidage eps (gas volume fraction, 0 < eps <= 1) and Re (>= 0) and returns
// F (dimensionless). The laws never clip: a caller that clips the voidage for the drag law
// (docs/physics.md 7.4: only the drag-law argument, e.g. eps >= 0.3) counts and reports it.
#pragma once

namespace fbmr::fluid {

// F(eps, Re): the dimensionless drag of one law.
using DragCoefficientFn = double (*)(double voidage, double reynolds) noexcept;

// Below this Re the inertial term of Beetstra is dropped (F = F0): evaluated at Re = 0 it is
// inf/inf = NaN (hazard 7); at Re = 1e-10 it is below 1e-12 of F0.
inline constexpr double c_beetstraStokesLimitRe = 1e-10;

// Half-width in voidage of the Ergun / Wen-Yu blend around eps = 0.8 (hazard 25).
inline constexpr double c_gidaspowBlendCentre = 0.8;
inline constexpr double c_gidaspowBlendHalfWidth = 0.02;

// Beetstra, van der Hoef & Kuipers (2007), AIChE J. 53(2) 489, monodisperse (docs/physics.md 4.1):
//   F = 10 phi/eps^2 + eps^2 (1 + 1.5 sqrt(phi))
//     + 0.413 Re/(24 eps^2) (1/eps + 3 phi eps + 8.4 Re^-0.343) / (1 + 10^(3 phi) Re^-(1+4 phi)/2)
// with phi = 1 - eps. Fitted for about 0.1 <= phi <= 0.6 and Re <= 1000; outside it, an
// extrapolation (at phi -> 0 it gives 16-36 % more drag than the single-sphere curve).
double beetstraDrag(double voidage, double reynolds) noexcept;

// Ergun (1952) in the model-A convention of Gidaspow (1994) (docs/physics.md 4.2):
//   beta = 150 phi^2 mu/(eps d^2) + 1.75 phi rho_g |u-v|/d   <=>   F = (150/18) phi/eps^2 + (1.75/18) Re/eps^2
// Valid for dense beds (eps below about 0.8), sphericity 1.
double ergunDrag(double voidage, double reynolds) noexcept;

// Wen & Yu (1966) in the convention of Gidaspow (1994) (docs/physics.md 4.2):
//   beta = (3/4) C_D eps phi rho_g |u-v| eps^-2.65 / d,  C_D = 24/Re (1 + 0.15 Re^0.687) (Re < 1000), else 0.44
//   <=>  F = (C_D Re / 24) eps^-3.65, which at eps = 1 is the Schiller-Naumann single-sphere drag.
// Intended for dilute suspensions (eps above about 0.8); the C_D switch at Re = 1000 has a 0.4 % step.
double wenYuDrag(double voidage, double reynolds) noexcept;

// Gidaspow (1994) Ergun / Wen-Yu, blended across eps = 0.8 instead of switched (hazard 25):
//   F = (1 - w) F_Ergun + w F_WenYu,  w = smoothstep((eps - 0.78) / 0.04),  smoothstep(t) = t^2 (3 - 2t)
// w is 0 for eps <= 0.78 (pure Ergun) and 1 for eps >= 0.82 (pure Wen-Yu), C1 in between. MFIX's
// GIDASPOW_BLEND uses w = atan(262.5 (eps - 0.8))/pi + 1/2 instead, whose tail leaves 0.3 % of
// Wen-Yu in a packed bed (eps = 0.4); the compact blend keeps the packed bed pure Ergun.
double gidaspowBlendedDrag(double voidage, double reynolds) noexcept;

// The blend weight w(eps) of gidaspowBlendedDrag, in [0, 1].
double gidaspowBlendWeight(double voidage) noexcept;

// The state of one particle's drag, in SI units.
struct DragInput {
  double diameter_m = 0.0;           // particle diameter d
  double voidage = 1.0;              // eps at the particle (0 < eps <= 1)
  double superficialSlip_m_s = 0.0;  // U_s = eps |u - v| (magnitude)
  double gasDensity_kg_m3 = 0.0;     // rho_g
  double viscosity_pa_s = 0.0;       // mu
};

// Re = rho_g U_s d / mu = eps rho_g |u - v| d / mu (docs/physics.md 4.1).
double superficialReynolds(const DragInput& in) noexcept;
// Magnitude of F_d = 3 pi mu d eps F |u - v| = 3 pi mu d F U_s (N), along u - v (docs/physics.md 4.1).
double dragForce_N(DragCoefficientFn law, const DragInput& in) noexcept;
// The factor 3 pi mu d eps F (kg/s) that multiplies the vector u - v to give F_d (docs/physics.md 5.6).
double dragFactor_kg_s(DragCoefficientFn law, const DragInput& in) noexcept;
// beta = 18 mu eps (1 - eps) F / d^2 (kg m^-3 s^-1) (docs/physics.md 4.1).
double momentumExchange_kg_m3_s(DragCoefficientFn law, const DragInput& in) noexcept;

}  // namespace fbmr::fluid
