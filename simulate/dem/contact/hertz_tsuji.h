// Contact laws of the paper's DEM (section 2.2, Table 2; docs/physics.md section 2): stateless,
// noexcept functions of plain inputs, SI units. The particle loop (dem/contact_forces.cpp) only
// computes geometry and calls these.
//
// Sign conventions (docs/physics.md 2.1): n points from i to j (or from the particle to the wall),
// overlap delta > 0 in contact, v_n = (v_i - v_j + ...) . n > 0 when approaching.
#pragma once

#include <cmath>

#include "simulate/dem/contact/coulomb_friction.h"
#include "simulate/dem/contact/simd.h"

namespace fbmr::contact {

// Effective elastic moduli of a pair (docs/physics.md 2.1):
//   1/E* = (1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j,   1/G* = (2 - nu_i)/G_i + (2 - nu_j)/G_j, G = E/(2(1+nu)).
inline double effectiveYoungs(double E_i, double nu_i, double E_j, double nu_j) noexcept {
  return 1.0 / ((1.0 - nu_i * nu_i) / E_i + (1.0 - nu_j * nu_j) / E_j);
}
inline double effectiveShear(double E_i, double nu_i, double E_j, double nu_j) noexcept {
  const double G_i = E_i / (2.0 * (1.0 + nu_i)), G_j = E_j / (2.0 * (1.0 + nu_j));
  return 1.0 / ((2.0 - nu_i) / G_i + (2.0 - nu_j) / G_j);
}

// Hertz stiffness k_n = 4/3 E* sqrt(R*)   [N m^-3/2]   (docs/physics.md 2.2; 1.555e6 for the paper's pair).
template <class T>
inline T hertzStiffness(double Estar_pa, T Rstar_m) noexcept {
  return (4.0 / 3.0) * Estar_pa * simd::sqrt(Rstar_m);
}

// Mindlin no-slip tangential stiffness coefficient k_t' = 8 G* sqrt(R*), so that
// k_t = k_t' sqrt(delta)   [N m^-3/2]   (docs/physics.md 2.4; 1.872e6 for the paper's pair).
template <class T>
inline T mindlinStiffness(double Gstar_pa, T Rstar_m) noexcept {
  return 8.0 * Gstar_pa * simd::sqrt(Rstar_m);
}

// The overlap and the two roots both laws need, taken once per contact (m, m^1/2, m^1/4).
// T is double, or simd::Double4 for four pairs at once (the pair kernel).
template <class T>
struct OverlapOf {
  T delta, sqrtDelta, quarterDelta;
  static OverlapOf of(T delta_m) noexcept {
    const T s = simd::sqrt(delta_m);
    return {delta_m, s, simd::sqrt(s)};
  }
};
using Overlap = OverlapOf<double>;

// Normal force magnitude along -n on i (positive = repulsive), Hertz spring + Tsuji dashpot:
//   F = k_n delta^{3/2} + alpha_n sqrt(m* k_n) delta^{1/4} v_n     (docs/physics.md 2.2)
// Not clipped: with alpha_n = 0.02 the attraction just before separation is a tiny fraction of
// the peak force (tested in tests/simulate/dem/collision_test.cpp).
// sqrtMk = sqrt(m* k_n), precomputed per pair type [kg s^-1 m^-1/4]; K is double or T.
template <class T, class K>
inline T normalForce(K kn, K sqrtMk, double alphaN, const OverlapOf<T>& o, T vn_m_s) noexcept {
  return kn * o.delta * o.sqrtDelta + alphaN * sqrtMk * o.quarterDelta * vn_m_s;
}

// Tsuji tangential force with Coulomb sliding (docs/physics.md 2.4):
//   k_t = k_t' sqrt(delta_n),  eta_t = alpha_t sqrt(m* k_t') delta_n^{1/4}, then coulombTangentialForce.
template <class T, class K>
inline TangentialOf<T> tangentialForce(K ktPrime, K sqrtMkt, double alphaT, double mu, const OverlapOf<T>& o, T fnAbs,
                                       T vtx, T vty, T vtz, T dsx, T dsy, T dsz) noexcept {
  const T kt = ktPrime * o.sqrtDelta;
  const T etat = alphaT * sqrtMkt * o.quarterDelta;
  return coulombTangentialForce(kt, etat, mu, fnAbs, vtx, vty, vtz, dsx, dsy, dsz);
}

// Head-on elastic Hertz collision (Johnson 1985; docs/physics.md 2.5), for tests and start-up checks:
//   delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^{2/5},  t_c = 2.868 (m*^2 / (R* E*^2 v))^{1/5}.
inline double hertzMaxOverlap(double mStar_kg, double Estar_pa, double Rstar_m, double v_m_s) noexcept {
  return std::pow(15.0 * mStar_kg * v_m_s * v_m_s / (16.0 * Estar_pa * std::sqrt(Rstar_m)), 0.4);
}
inline double hertzContactTime(double mStar_kg, double Estar_pa, double Rstar_m, double v_m_s) noexcept {
  return 2.868 * std::pow(mStar_kg * mStar_kg / (Rstar_m * Estar_pa * Estar_pa * v_m_s), 0.2);
}

}  // namespace fbmr::contact
