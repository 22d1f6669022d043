// Contact laws of the paper's DEM (section 2.2, Table 2; docs/physics.md section 2): stateless,
// noexcept functions of plain inputs, SI units. The particle loop (dem/contact_forces.cpp) only
// computes geometry and calls these.
//
// Sign conventions (docs/physics.md 2.1): n points from i to j (or from the particle to the wall),
// overlap delta > 0 in contact, v_n = (v_i - v_j + ...) . n > 0 when approaching.
#pragma once

#include <cmath>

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

// Result of the tangential law: force on i and the updated spring displacement.
template <class T>
struct TangentialOf {
  T fx, fy, fz;     // N
  T dx, dy, dz;     // m, spring displacement after the Coulomb limit
};

// Tsuji tangential force with Coulomb sliding (docs/physics.md 2.4):
//   trial F* = -k_t delta_t - eta_t v_t,  k_t = k_t' sqrt(delta_n),  eta_t = alpha_t sqrt(m* k_t') delta_n^{1/4}
//   |F*| <= mu |F_n|: stick, F = F*;   else slide: F = -mu |F_n| t, t = v_t/|v_t| (or -F*/|F*| when
//   |v_t| ~ 0), and the spring is set to the Coulomb limit, delta_t = -F/k_t.
// ds* is the spring displacement already rotated into the tangent plane and incremented by v_t dt.
// Both outcomes are computed and one selected (no branches, so that it runs on SIMD lanes).
template <class T, class K>
inline TangentialOf<T> tangentialForce(K ktPrime, K sqrtMkt, double alphaT, double mu, const OverlapOf<T>& o,
                                       T fnAbs, T vtx, T vty, T vtz, T dsx, T dsy, T dsz) noexcept {
  using simd::select;
  const T kt = ktPrime * o.sqrtDelta;
  const T etat = alphaT * sqrtMkt * o.quarterDelta;
  const T fx = -kt * dsx - etat * vtx, fy = -kt * dsy - etat * vty, fz = -kt * dsz - etat * vtz;
  const T trial2 = fx * fx + fy * fy + fz * fz;
  const T limit = mu * fnAbs;
  const simd::MaskOf<T> stick = trial2 <= limit * limit;
  // Every lane sticks (most contacts of a bed at rest): the selects below would keep exactly these
  // values, so skip the sliding branch's two roots and four divisions.
  if (simd::all(stick)) return {fx, fy, fz, dsx, dsy, dsz};
  // Sliding direction t = v_t/|v_t|, or -F*/|F*| when |v_t| ~ 0 (|v_t| <= 1e-12 m/s): one root of
  // the chosen square and one division for the three components.
  const T vt2 = vtx * vtx + vty * vty + vtz * vtz;
  const simd::MaskOf<T> alongV = vt2 > 1e-24;
  const T invLen = 1.0 / simd::sqrt(select(alongV, vt2, trial2));
  const T tx = select(alongV, vtx, -fx) * invLen, ty = select(alongV, vty, -fy) * invLen,
          tz = select(alongV, vtz, -fz) * invLen;
  const T sfx = -limit * tx, sfy = -limit * ty, sfz = -limit * tz;
  // Spring at the Coulomb limit (docs/physics.md 2.4).
  const simd::MaskOf<T> stiff = kt > 0.0;
  const T inv = select(stiff, 1.0 / select(stiff, kt, simd::splat<T>(1.0)), simd::splat<T>(0.0));
  return {select(stick, fx, sfx),  select(stick, fy, sfy),  select(stick, fz, sfz),
          select(stick, dsx, -sfx * inv), select(stick, dsy, -sfy * inv), select(stick, dsz, -sfz * inv)};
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
