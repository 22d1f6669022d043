// What a contact law provides (the registry, contact/contact_laws.h, lists the laws). A law is a
// struct of static functions, templates over double and simd::Double4 where the pair kernel calls
// them, branch-free:
//
//   name                                 the scene value of contact.model
//   pairConstants(mat, E*, G*, R*, m*)   PairConstantsOf<T>: the stiffnesses of one contact type
//   forces(mat, k, delta, v_n, v_t, s)   ContactForcesOf<T>: normal force and tangential force with
//                                        the Coulomb limit (contact/coulomb_friction.h), s being
//                                        the spring already rotated and advanced by v_t dt
//   contactTime_s(mat, E*, R*, m*, v)    duration of a head-on collision at speed v (time-step checks)
//   restitution(mat)                     the coefficient of restitution it implies (the log)
//   modeRates(mat, E*, G*, R*, m*, v)    ContactModeRates: the normal and tangential-rotational
//                                        angular frequencies at the peak overlap of an impact at v
//                                        (docs/physics.md 6.3, the AB3 step limit)
//   summary                              one line for the log
//   exclusiveSceneKeys, readScene        its own scene keys (refused under another law) and their
//                                        reading into ContactMaterial
//
// evaluateContact (contact/evaluate_contact.h) does the geometry common to every law.
#pragma once

#include "simulate/dem/contact/coulomb_friction.h"

namespace fbmr::dem {

// Stiffness and damping scales of one contact type: k_n, sqrt(m* k_n), k_t, sqrt(m* k_t). For
// Hertz-Mindlin the stiffnesses are the coefficients of delta^{3/2} and of sqrt(delta) (N m^-3/2,
// k_t = k_t'); for the linear law, springs in N/m.
template <class T>
struct PairConstantsOf {
  T kn, sqrtMkn, kt, sqrtMkt;
};
using PairConstants = PairConstantsOf<double>;

// The normal force along -n on i (N, positive = repulsive) and the tangential result.
template <class T>
struct ContactForcesOf {
  T fn;
  contact::TangentialOf<T> tangential;
};

// Angular frequencies of a contact's two stiff modes (rad/s): the normal spring on m*, and the
// tangential spring on the contact point's effective mass (2/7) m* (a sphere's contact point
// moves by translation and rotation: 1/m_eff = 1/m + R^2/I = 7/(2 m) per sphere), so that
// omega_t = sqrt(7 k_t / (2 m*)).
struct ContactModeRates {
  double normal_1_s = 0.0, tangential_1_s = 0.0;
};

}  // namespace fbmr::dem
