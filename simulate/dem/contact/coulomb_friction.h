// The tangential spring-dashpot with Coulomb sliding that every contact law here shares
// (docs/physics.md 2.4): a law supplies the tangential stiffness k_t and damping eta_t of the
// contact, this applies the trial force and the Coulomb limit. Branch-free (selects), over double
// and simd::Double4.
#pragma once

#include "simulate/dem/contact/simd.h"

namespace fbmr::contact {

// Result of the tangential law: force on i and the updated spring displacement.
template <class T>
struct TangentialOf {
  T fx, fy, fz;  // N
  T dx, dy, dz;  // m, spring displacement after the Coulomb limit
};

//   trial F* = -k_t delta_t - eta_t v_t
//   |F*| <= mu |F_n|: stick, F = F*;   else slide: F = -mu |F_n| t, t = v_t/|v_t| (or -F*/|F*| when
//   |v_t| ~ 0), and the spring is set to the Coulomb limit, delta_t = -F/k_t.
// ds* is the spring displacement already rotated into the tangent plane and incremented by v_t dt.
// Both outcomes are computed and one selected (no branches, so that it runs on SIMD lanes).
template <class T>
inline TangentialOf<T> coulombTangentialForce(T kt, T etat, double mu, T fnAbs, T vtx, T vty, T vtz, T dsx, T dsy,
                                              T dsz) noexcept {
  using simd::select;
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
  return {select(stick, fx, sfx),         select(stick, fy, sfy),         select(stick, fz, sfz),
          select(stick, dsx, -sfx * inv), select(stick, dsy, -sfy * inv), select(stick, dsz, -sfz * inv)};
}

}  // namespace fbmr::contact
