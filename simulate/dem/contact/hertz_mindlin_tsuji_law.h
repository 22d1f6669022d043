// The paper's contact law (section 2.2, Table 2; docs/physics.md 2.2 - 2.5): Hertz spring, Tsuji
// dashpot, Mindlin no-slip tangential stiffness with the Tsuji dashpot and Coulomb sliding. The
// formulas are in contact/hertz_tsuji.h; this adapts them to the law interface (contact_law.h).
#pragma once

#include <array>
#include <cmath>

#include "common/scene.h"
#include "simulate/dem/contact/contact_law.h"
#include "simulate/dem/contact/hertz_tsuji.h"
#include "simulate/dem/dem_config.h"

namespace fbmr::dem {

struct HertzMindlinTsujiLaw {
  static constexpr const char* name = "hertz_tsuji";
  static constexpr const char* summary = "Hertz + Tsuji dashpot, Mindlin tangential stiffness, Coulomb sliding";
  // The scene keys of this law alone, refused under another law (readContactLaw). Not
  // contact.normal_damping: the shipped scenes give it, and under another law it stays unread, so
  // that `--set contact.model=...` switches any of them.
  static constexpr std::array<const char*, 0> exclusiveSceneKeys = {};
  static void readScene(const Scene& scene, ContactMaterial& m) {
    m.alphaN = scene.getDouble("contact.normal_damping");
  }

  // k_n = 4/3 E* sqrt(R*), k_t' = 8 G* sqrt(R*) (docs/physics.md 2.2, 2.4).
  template <class T>
  static PairConstantsOf<T> pairConstants(const ContactMaterial&, double Estar, double Gstar, T Rstar,
                                          T mStar) noexcept {
    const T kn = contact::hertzStiffness(Estar, Rstar), kt = contact::mindlinStiffness(Gstar, Rstar);
    return {kn, simd::sqrt(mStar * kn), kt, simd::sqrt(mStar * kt)};
  }

  template <class T, class K>
  static ContactForcesOf<T> forces(const ContactMaterial& mat, const PairConstantsOf<K>& k, T delta, T vn, T vtx, T vty,
                                   T vtz, T sx, T sy, T sz) noexcept {
    const auto o = contact::OverlapOf<T>::of(delta);
    const T fn = contact::normalForce(k.kn, k.sqrtMkn, mat.alphaN, o, vn);
    return {fn, contact::tangentialForce(k.kt, k.sqrtMkt, mat.alphaT, mat.friction, o, simd::abs(fn), vtx, vty, vtz, sx,
                                         sy, sz)};
  }

  // The elastic Hertz time (docs/physics.md 2.5); the Tsuji dashpot at alpha_n = 0.02 lengthens it
  // by well under a step.
  static double contactTime_s(const ContactMaterial&, double Estar, double Rstar, double mStar, double v) noexcept {
    return contact::hertzContactTime(mStar, Estar, Rstar, v);
  }

  // docs/physics.md 2.2: e(alpha_n) of the Tsuji dashpot (speed-independent), from RK4 at
  // dt = t_c/5000, interpolated; NaN beyond the table.
  static double restitution(const ContactMaterial& mat) noexcept {
    static const double alpha[] = {0, 0.01, 0.02, 0.04, 0.05, 0.075, 0.1, 0.2, 0.3, 0.5};
    static const double e[] = {1.000, 0.986, 0.972, 0.945, 0.932, 0.900, 0.869, 0.754, 0.654, 0.486};
    const double a = mat.alphaN;
    if (a >= 0.5) return NAN;
    for (int k = 0; k < 9; ++k)
      if (a <= alpha[k + 1]) return e[k] + (e[k + 1] - e[k]) * (a - alpha[k]) / (alpha[k + 1] - alpha[k]);
    return NAN;
  }

  // At the Hertz peak overlap delta_max of an impact at v: the normal tangent stiffness
  // dF_n/d delta = 3/2 k_n sqrt(delta_max) and the Mindlin k_t = k_t' sqrt(delta_max)
  // (docs/physics.md 2.4, 6.3).
  static ContactModeRates modeRates(const ContactMaterial& mat, double Estar, double Gstar, double Rstar, double mStar,
                                    double v) noexcept {
    const PairConstants k = pairConstants(mat, Estar, Gstar, Rstar, mStar);
    const double root = std::sqrt(contact::hertzMaxOverlap(mStar, Estar, Rstar, v));
    return {std::sqrt(1.5 * k.kn * root / mStar), std::sqrt(3.5 * k.kt * root / mStar)};
  }
};

}  // namespace fbmr::dem
