// One contact evaluated from its geometry: normal velocity, tangential spring rotation and update,
// then the law's normal and tangential forces (contact_law.h; docs/physics.md 2.1 - 2.4, 2.6).
// Shared by the pair kernel (dem/pair_kernel.cpp, four pairs at a time) and the wall contacts
// (dem/contact_forces.cpp). T is double or simd::Double4; selects replace branches.
#pragma once

#include "simulate/dem/contact/contact_law.h"
#include "simulate/dem/contact/simd.h"
#include "simulate/dem/dem_config.h"

namespace fbmr::dem {

template <class T>
struct Vec3 {
  T x, y, z;
};
using Vec = Vec3<double>;
template <class T>
inline Vec3<T> cross(Vec3<T> a, Vec3<T> b) noexcept {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T>
inline T dot(Vec3<T> a, Vec3<T> b) noexcept {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

// Rotates a stored spring into the current tangent plane, keeping its length (docs/physics.md 2.4).
// A spring with no component in the plane (or none at all) becomes zero.
template <class T>
inline Vec3<T> projectSpring(Vec3<T> s, Vec3<T> n) noexcept {
  using simd::select;
  const T len2 = dot(s, s);
  const T sn = dot(s, n);
  const Vec3<T> p{s.x - sn * n.x, s.y - sn * n.y, s.z - sn * n.z};
  const T p2 = dot(p, p);
  const simd::MaskOf<T> inPlane = p2 > 0.0;
  const T zero = simd::splat<T>(0.0);
  const T scale = simd::sqrt(len2 / select(inPlane, p2, simd::splat<T>(1.0)));
  return {select(inPlane, p.x * scale, zero), select(inPlane, p.y * scale, zero), select(inPlane, p.z * scale, zero)};
}

// One contact: relative contact-point velocity v (of i w.r.t. j or the wall, m/s), normal n
// (i -> j), overlap delta (m, >= 0); returns the force on i (N) and n x F_t (N), and updates the
// spring (m) by the law's forces (contact_law.h). With friction <= 0 there is no tangential force
// and the spring stays zero. K is double (one set of constants for every pair) or T.
template <class T>
struct ContactResultOf {
  Vec3<T> force, nCrossFt;
};
using ContactResult = ContactResultOf<double>;
template <class Law, class T, class K>
inline ContactResultOf<T> evaluateContact(const ContactMaterial& mat, const PairConstantsOf<K>& k, T delta, Vec3<T> n,
                                          Vec3<T> v, Vec3<T>& spring, double dt) noexcept {
  const T vn = dot(v, n);
  const Vec3<T> vt{v.x - vn * n.x, v.y - vn * n.y, v.z - vn * n.z};
  Vec3<T> s = projectSpring(spring, n);
  s = {s.x + vt.x * dt, s.y + vt.y * dt, s.z + vt.z * dt};
  const ContactForcesOf<T> f = Law::forces(mat, k, delta, vn, vt.x, vt.y, vt.z, s.x, s.y, s.z);
  const contact::TangentialOf<T>& t = f.tangential;
  const bool frictional = mat.friction > 0.0;
  const T zero = simd::splat<T>(0.0);
  spring = {frictional ? t.dx : zero, frictional ? t.dy : zero, frictional ? t.dz : zero};
  const Vec3<T> ft{frictional ? t.fx : zero, frictional ? t.fy : zero, frictional ? t.fz : zero};
  return {{-f.fn * n.x + ft.x, -f.fn * n.y + ft.y, -f.fn * n.z + ft.z}, cross(n, ft)};
}

}  // namespace fbmr::dem
