#include "simulate/dem/contact_forces.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "simulate/dem/contact/hertz_tsuji.h"

namespace fbmr::dem {

namespace {

struct Vec {
  double x, y, z;
};
inline Vec cross(Vec a, Vec b) noexcept { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
inline double dot(Vec a, Vec b) noexcept { return a.x * b.x + a.y * b.y + a.z * b.z; }

// Rotates a stored spring into the current tangent plane, keeping its length (physics.md 2.4).
inline Vec projectSpring(Vec s, Vec n) noexcept {
  const double len2 = dot(s, s);
  if (len2 == 0.0) return s;
  const double sn = dot(s, n);
  Vec p{s.x - sn * n.x, s.y - sn * n.y, s.z - sn * n.z};
  const double p2 = dot(p, p);
  if (p2 == 0.0) return {0.0, 0.0, 0.0};
  const double scale = std::sqrt(len2 / p2);
  return {p.x * scale, p.y * scale, p.z * scale};
}

// Stiffness and damping constants of one contact, from E*, G*, R*, m* (physics.md 2.2, 2.4).
struct PairConstants {
  double kn, sqrtMkn, ktPrime, sqrtMkt;
};
inline PairConstants pairConstants(double Estar, double Gstar, double Rstar, double mStar) noexcept {
  const double kn = contact::hertzStiffness(Estar, Rstar), kt = contact::mindlinStiffness(Gstar, Rstar);
  return {kn, std::sqrt(mStar * kn), kt, std::sqrt(mStar * kt)};
}

// One contact: relative contact-point velocity v (of i w.r.t. j or the wall), normal n (i -> j),
// overlap delta; returns the force on i and n x F_t, and updates the spring.
struct ContactResult {
  Vec force, nCrossFt;
};
inline ContactResult evaluateContact(const ContactMaterial& mat, const PairConstants& k, double delta, Vec n, Vec v,
                                     Vec& spring, double dt) noexcept {
  const double vn = dot(v, n);
  const contact::Overlap o = contact::Overlap::of(delta);
  const double fn = contact::normalForce(k.kn, k.sqrtMkn, mat.alphaN, o, vn);
  Vec f{-fn * n.x, -fn * n.y, -fn * n.z};
  if (mat.friction <= 0.0) {
    spring = {0.0, 0.0, 0.0};
    return {f, {0.0, 0.0, 0.0}};
  }
  const Vec vt{v.x - vn * n.x, v.y - vn * n.y, v.z - vn * n.z};
  Vec s = projectSpring(spring, n);
  s = {s.x + vt.x * dt, s.y + vt.y * dt, s.z + vt.z * dt};
  const auto t = contact::tangentialForce(k.ktPrime, k.sqrtMkt, mat.alphaT, mat.friction, o, std::abs(fn), vt.x,
                                          vt.y, vt.z, s.x, s.y, s.z);
  spring = {t.dx, t.dy, t.dz};
  const Vec ft{t.fx, t.fy, t.fz};
  f = {f.x + ft.x, f.y + ft.y, f.z + ft.z};
  return {f, cross(n, ft)};
}

// True if every particle has the same radius and mass: the pair constants are then computed once.
bool monodisperse(const ParticleState& s) noexcept {
  for (std::size_t i = 1; i < s.size(); ++i)
    if (s.radius[i] != s.radius[0] || s.mass[i] != s.mass[0]) return false;
  return true;
}

void resizeKeeping(Vec3Array& a, std::size_t n) {
  if (a.size() == n) return;
  a.x.resize(n);
  a.y.resize(n);
  a.z.resize(n);
}

}  // namespace

void ContactForces::resize(std::size_t n) {
  for (auto& w : wallSpring)
    if (w.size() != n) {
      w.resize(n);
      monodisperse_ = -1;
    }
  if (wallTouching_.size() != n) wallSpringsChanged();
}

void ContactForces::wallSpringsChanged() {
  const std::size_t n = wallSpring[0].size();
  wallTouching_.assign(n, 0);
  for (int w = 0; w < wallCount; ++w)
    for (std::size_t i = 0; i < n; ++i)
      if (wallSpring[w].x[i] != 0.0 || wallSpring[w].y[i] != 0.0 || wallSpring[w].z[i] != 0.0)
        wallTouching_[i] |= static_cast<std::uint8_t>(1u << w);
}

void ContactForces::pairLoop(const ParticleState& s, NeighbourList& list, double dt, ContactStats& stats) {
  const std::size_t n = s.size();
  const std::uint32_t* __restrict off = list.offsets().data();
  const std::uint32_t* __restrict partner = list.partners().data();
  pairResult_.resize(list.partners().size());
  resizeKeeping(ownForce_, n);
  resizeKeeping(ownTorque_, n);
  const ContactMaterial& mat = config_.particle;
  const double Estar = contact::effectiveYoungs(mat.youngs_pa, mat.poisson, mat.youngs_pa, mat.poisson);
  const double Gstar = contact::effectiveShear(mat.youngs_pa, mat.poisson, mat.youngs_pa, mat.poisson);
  const bool mono = monodisperse_ == 1;
  const PairConstants monoK =
      n ? pairConstants(Estar, Gstar, 0.5 * s.radius[0], 0.5 * s.mass[0]) : PairConstants{0, 0, 0, 0};
  // Raw pointers: the compiler may then keep them in registers (no aliasing with the outputs).
  const double *__restrict px = s.position.x.data(), *__restrict py = s.position.y.data(),
                           *__restrict pz = s.position.z.data();
  const double *__restrict vx = s.velocity.x.data(), *__restrict vy = s.velocity.y.data(),
                           *__restrict vz = s.velocity.z.data();
  const double *__restrict wx = s.angularVelocity.x.data(), *__restrict wy = s.angularVelocity.y.data(),
                           *__restrict wz = s.angularVelocity.z.data();
  const double *__restrict rad = s.radius.data(), *__restrict mass = s.mass.data();
  double *__restrict sx = list.spring.x.data(), *__restrict sy = list.spring.y.data(), *__restrict sz = list.spring.z.data();
  std::uint8_t* __restrict touching = list.touching.data();
  PairResult* __restrict result = pairResult_.data();
  std::uint64_t contacts = 0;
  double worst = 0.0;
#pragma omp parallel for if (n >= c_minParallelParticles) schedule(dynamic, 512) reduction(+ : contacts) reduction(max : worst)
  for (std::size_t i = 0; i < n; ++i) {
    const double xi = px[i], yi = py[i], zi = pz[i], ri = rad[i];
    double ofx = 0, ofy = 0, ofz = 0, otx = 0, oty = 0, otz = 0;  // i's own pairs, ascending j
    for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
      const std::uint32_t j = partner[k];
      const Vec d{px[j] - xi, py[j] - yi, pz[j] - zi};
      const double dist2 = dot(d, d), rsum = ri + rad[j];
      if (dist2 >= rsum * rsum) {
        if (touching[k]) {  // the contact just opened: forget its spring
          touching[k] = 0;
          sx[k] = sy[k] = sz[k] = 0.0;
        }
        result[k].touching = 0;
        continue;
      }
      touching[k] = 1;
      ++contacts;
      const double dist = std::sqrt(dist2);
      // Two centres at the same point: any normal will do; pick +z (tested: no NaN).
      const double inv = dist > 0.0 ? 1.0 / dist : 0.0;
      const Vec nrm = dist > 0.0 ? Vec{d.x * inv, d.y * inv, d.z * inv} : Vec{0.0, 0.0, 1.0};
      const double delta = rsum - dist;
      worst = std::max(worst, delta / (2.0 * std::min(ri, rad[j])));
      // v_ij = v_i - v_j + (R_i w_i + R_j w_j) x n   (physics.md 2.1)
      const Vec rw{ri * wx[i] + rad[j] * wx[j], ri * wy[i] + rad[j] * wy[j], ri * wz[i] + rad[j] * wz[j]};
      const Vec spin = cross(rw, nrm);
      const Vec vij{vx[i] - vx[j] + spin.x, vy[i] - vy[j] + spin.y, vz[i] - vz[j] + spin.z};
      const PairConstants kc =
          mono ? monoK
               : pairConstants(Estar, Gstar, ri * rad[j] / rsum, mass[i] * mass[j] / (mass[i] + mass[j]));
      Vec spring{sx[k], sy[k], sz[k]};
      const ContactResult r = evaluateContact(mat, kc, delta, nrm, vij, spring, dt);
      sx[k] = spring.x;
      sy[k] = spring.y;
      sz[k] = spring.z;
      result[k] = {r.force.x, r.force.y, r.force.z, r.nCrossFt.x, r.nCrossFt.y, r.nCrossFt.z, 1};
      ofx += r.force.x; ofy += r.force.y; ofz += r.force.z;
      otx += r.nCrossFt.x; oty += r.nCrossFt.y; otz += r.nCrossFt.z;
    }
    ownForce_.x[i] = ofx; ownForce_.y[i] = ofy; ownForce_.z[i] = ofz;
    ownTorque_.x[i] = otx; ownTorque_.y[i] = oty; ownTorque_.z[i] = otz;
  }
  stats.pairContacts = contacts;
  stats.maxOverlapFraction = worst;
}

void ContactForces::gather(const ParticleState& s, const NeighbourList& list, double dt, Vec3Array& force,
                           Vec3Array& torque, ContactStats& stats) {
  const std::size_t n = s.size();
  const std::uint32_t* __restrict roff = list.reverseOffsets().data();
  const std::uint32_t* __restrict rpair = list.reversePairs().data();
  const PairResult* __restrict result = pairResult_.data();
  std::uint8_t* __restrict wallTouching = wallTouching_.data();
  const ContactMaterial& wm = config_.wall;
  const ContactMaterial& pm = config_.particle;
  const double Estar = contact::effectiveYoungs(pm.youngs_pa, pm.poisson, wm.youngs_pa, wm.poisson);
  const double Gstar = contact::effectiveShear(pm.youngs_pa, pm.poisson, wm.youngs_pa, wm.poisson);
  const double Rw = config_.bedRadius_m, H = config_.domainHeight_m;
  const bool lid = config_.lid;
  const bool mono = monodisperse_ == 1;
  const PairConstants monoWall = n ? pairConstants(Estar, Gstar, s.radius[0], s.mass[0]) : PairConstants{0, 0, 0, 0};
  const auto& p = s.position;
  const auto& v = s.velocity;
  const auto& w = s.angularVelocity;
  std::uint64_t wallContacts = 0;
  double worst = 0.0;
#pragma omp parallel for if (n >= c_minParallelParticles) schedule(static) reduction(+ : wallContacts) reduction(max : worst)
  for (std::size_t i = 0; i < n; ++i) {
    // Pairs in a fixed order: as i (ascending j, summed in the pair loop), then as j (ascending
    // pair index): the sums do not depend on the thread count.
    double fx = ownForce_.x[i], fy = ownForce_.y[i], fz = ownForce_.z[i];
    double tx = ownTorque_.x[i], ty = ownTorque_.y[i], tz = ownTorque_.z[i];
    for (std::uint32_t r = roff[i]; r < roff[i + 1]; ++r) {
      const PairResult& pr = result[rpair[r]];
      if (!pr.touching) continue;
      fx -= pr.fx; fy -= pr.fy; fz -= pr.fz;
      tx += pr.tx; ty += pr.ty; tz += pr.tz;
    }
    const double Ri = s.radius[i];
    tx *= Ri; ty *= Ri; tz *= Ri;  // T = R n x F_t for both partners (physics.md 2.4)

    // Walls (physics.md 3): m* = m_i, R* = R_i, each wall its own spring.
    const double rc = std::sqrt(p.x[i] * p.x[i] + p.y[i] * p.y[i]);
    const double deltaWall[wallCount] = {rc + Ri - Rw, Ri - p.z[i], lid ? p.z[i] + Ri - H : -1.0};
    for (int wall = 0; wall < wallCount; ++wall) {
      Vec3Array& ws = wallSpring[wall];
      const double delta = deltaWall[wall];
      const auto bit = static_cast<std::uint8_t>(1u << wall);
      if (delta <= 0.0 || (wall == wallCylinder && rc < 1e-12)) {
        if (wallTouching[i] & bit) {  // the contact just opened: forget its spring
          wallTouching[i] &= static_cast<std::uint8_t>(~bit);
          ws.x[i] = ws.y[i] = ws.z[i] = 0.0;
        }
        continue;
      }
      wallTouching[i] |= bit;
      ++wallContacts;
      worst = std::max(worst, delta / (2.0 * Ri));
      const Vec nrm = wall == wallCylinder ? Vec{p.x[i] / rc, p.y[i] / rc, 0.0}
                      : wall == wallPlate  ? Vec{0.0, 0.0, -1.0}
                                           : Vec{0.0, 0.0, 1.0};
      const Vec spin = cross(Vec{Ri * w.x[i], Ri * w.y[i], Ri * w.z[i]}, nrm);
      const Vec vc{v.x[i] + spin.x, v.y[i] + spin.y, v.z[i] + spin.z};  // wall at rest
      Vec spring{ws.x[i], ws.y[i], ws.z[i]};
      const ContactResult r = evaluateContact(wm, mono ? monoWall : pairConstants(Estar, Gstar, Ri, s.mass[i]), delta,
                                              nrm, vc, spring, dt);
      ws.x[i] = spring.x; ws.y[i] = spring.y; ws.z[i] = spring.z;
      fx += r.force.x; fy += r.force.y; fz += r.force.z;
      tx += Ri * r.nCrossFt.x; ty += Ri * r.nCrossFt.y; tz += Ri * r.nCrossFt.z;
    }
    force.x[i] += fx; force.y[i] += fy; force.z[i] += fz;
    torque.x[i] = tx; torque.y[i] = ty; torque.z[i] = tz;
  }
  stats.wallContacts = wallContacts;
  stats.maxOverlapFraction = std::max(stats.maxOverlapFraction, worst);
}

ContactStats ContactForces::compute(const ParticleState& s, NeighbourList& list, double dt, Vec3Array& force,
                                    Vec3Array& torque) {
  resize(s.size());
  if (monodisperse_ < 0) monodisperse_ = monodisperse(s) ? 1 : 0;
  ContactStats stats;
  const auto t0 = std::chrono::steady_clock::now();
  pairLoop(s, list, dt, stats);
  const auto t1 = std::chrono::steady_clock::now();
  gather(s, list, dt, force, torque, stats);
  const auto t2 = std::chrono::steady_clock::now();
  pairSeconds += std::chrono::duration<double>(t1 - t0).count();
  gatherSeconds += std::chrono::duration<double>(t2 - t1).count();
  return stats;
}

WorstContact findWorstContact(const ParticleState& s, const NeighbourList& list, const DemConfig& config) {
  WorstContact worst;
  const auto& p = s.position;
  for (std::uint32_t i = 0; i + 1 < list.offsets().size(); ++i) {
    for (std::uint32_t k = list.offsets()[i]; k < list.offsets()[i + 1]; ++k) {
      const std::uint32_t j = list.partners()[k];
      const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], dz = p.z[j] - p.z[i];
      const double delta = s.radius[i] + s.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
      const double f = delta / (2.0 * std::min(s.radius[i], s.radius[j]));
      if (f > worst.overlapFraction) worst = {i, j, f};
    }
    const double rc = std::sqrt(p.x[i] * p.x[i] + p.y[i] * p.y[i]), Ri = s.radius[i];
    const double walls[wallCount] = {rc + Ri - config.bedRadius_m, Ri - p.z[i],
                                     config.lid ? p.z[i] + Ri - config.domainHeight_m : -1.0};
    for (int w = 0; w < wallCount; ++w)
      if (walls[w] / (2.0 * Ri) > worst.overlapFraction) worst = {i, -1 - w, walls[w] / (2.0 * Ri)};
  }
  return worst;
}

}  // namespace fbmr::dem
