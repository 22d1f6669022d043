// Linear spring-dashpot ("Hooke") contact law with the damping set by a coefficient of
// restitution, as LIGGGHTS (model hooke) and MercuryDPM (LinearViscoelastic) offer it, for
// comparison with the paper's Hertz-Tsuji law (docs/physics.md 2.6):
//
//   F_n = k_n delta + alpha_n sqrt(m* k_n) v_n,     alpha_n = 2 zeta
//   zeta = -ln e / sqrt(pi^2 + ln^2 e)   <=>   e = exp(-pi zeta / sqrt(1 - zeta^2))
//   t_c  = pi / (omega_0 sqrt(1 - zeta^2)),  omega_0 = sqrt(k_n / m*)   (both speed-independent)
//   k_n  = m* V^2 / delta_H(V)^2: the spring whose peak overlap at the characteristic speed V
//          (contact.characteristic_velocity_m_s) is Hertz's, delta_H = (15 m* V^2 / (16 E* sqrt(R*)))^{2/5};
//          the same as LIGGGHTS's k_n = 16/15 sqrt(R*) E* (15 m* V^2 / (16 sqrt(R*) E*))^{1/5}
//   k_t  = (2/7) k_n: the tangential-rotational mode (effective mass 2/7 m*) then oscillates at the
//          normal mode's frequency (Schaefer, Dippel & Wolf 1996)
//   F_t  = -k_t delta_t - alpha_t sqrt(m* k_t) v_t with the Coulomb limit (contact/coulomb_friction.h)
//
// The force is not clipped, so the collision ends where delta returns to zero and e and t_c are
// exactly the damped oscillator's.
#pragma once

#include <array>
#include <cmath>
#include <numbers>

#include "common/scene.h"
#include "simulate/dem/contact/contact_law.h"
#include "simulate/dem/contact/hertz_tsuji.h"
#include "simulate/dem/dem_config.h"

namespace fbmr::contact {

// zeta(e) and e(zeta) of the linear damped oscillator (header comment).
inline double linearDampingRatio(double restitution) noexcept {
  const double l = std::log(restitution);
  return -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}
inline double linearRestitution(double dampingRatio) noexcept {
  return std::exp(-std::numbers::pi * dampingRatio / std::sqrt(1.0 - dampingRatio * dampingRatio));
}
inline constexpr double c_linearTangentialStiffnessRatio = 2.0 / 7.0;  // k_t / k_n

// k_n = m* V^2 / delta_H^2 = m* V^2 (15 m* V^2 / (16 E* sqrt(R*)))^{-4/5}   (N/m).
template <class T>
inline T linearNormalStiffness(double Estar_pa, T Rstar_m, T mStar_kg, double V_m_s) noexcept {
  const T mv2 = mStar_kg * (V_m_s * V_m_s);
  return mv2 * simd::pow(15.0 * mv2 / (16.0 * Estar_pa * simd::sqrt(Rstar_m)), -0.8);
}

}  // namespace fbmr::contact

namespace fbmr::dem {

struct LinearSpringDashpotLaw {
  static constexpr const char* name = "linear_spring_dashpot";
  static constexpr const char* summary = "linear spring-dashpot (Hooke), damping from restitution, Coulomb sliding";
  static constexpr std::array<const char*, 2> exclusiveSceneKeys = {"contact.restitution",
                                                                    "contact.characteristic_velocity_m_s"};
  static void readScene(const Scene& scene, ContactMaterial& m) {
    m.alphaN = 2.0 * contact::linearDampingRatio(scene.getDouble("contact.restitution"));
    m.characteristicVelocity_m_s = scene.getDouble("contact.characteristic_velocity_m_s");
  }

  template <class T>
  static PairConstantsOf<T> pairConstants(const ContactMaterial& mat, double Estar, double, T Rstar, T mStar) noexcept {
    const T kn = contact::linearNormalStiffness(Estar, Rstar, mStar, mat.characteristicVelocity_m_s);
    const T kt = contact::c_linearTangentialStiffnessRatio * kn;
    return {kn, simd::sqrt(mStar * kn), kt, simd::sqrt(mStar * kt)};
  }

  template <class T, class K>
  static ContactForcesOf<T> forces(const ContactMaterial& mat, const PairConstantsOf<K>& k, T delta, T vn, T vtx, T vty,
                                   T vtz, T sx, T sy, T sz) noexcept {
    const T fn = k.kn * delta + mat.alphaN * k.sqrtMkn * vn;
    const T kt = simd::lanes<T>(k.kt), etat = simd::lanes<T>(mat.alphaT * k.sqrtMkt);
    return {fn, contact::coulombTangentialForce(kt, etat, mat.friction, simd::abs(fn), vtx, vty, vtz, sx, sy, sz)};
  }

  static double contactTime_s(const ContactMaterial& mat, double Estar, double Rstar, double mStar, double) noexcept {
    const double zeta = 0.5 * mat.alphaN;
    const double omega0 = std::sqrt(pairConstants(mat, Estar, 0.0, Rstar, mStar).kn / mStar);
    return std::numbers::pi / (omega0 * std::sqrt(1.0 - zeta * zeta));
  }

  static double restitution(const ContactMaterial& mat) noexcept {
    return mat.alphaN < 2.0 ? contact::linearRestitution(0.5 * mat.alphaN) : 0.0;
  }

  static ContactModeRates modeRates(const ContactMaterial& mat, double Estar, double Gstar, double Rstar, double mStar,
                                    double) noexcept {
    const PairConstants k = pairConstants(mat, Estar, Gstar, Rstar, mStar);
    return {std::sqrt(k.kn / mStar), std::sqrt(3.5 * k.kt / mStar)};
  }
};

}  // namespace fbmr::dem
