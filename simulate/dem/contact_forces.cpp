#include "simulate/dem/contact_forces.h"

#include <algorithm>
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

// One contact: relative contact-point velocity v (of i w.r.t. j or the wall), normal n (i -> j),
// overlap delta; returns the force on i and n x F_t, and updates the spring.
struct ContactResult {
  Vec force, nCrossFt;
};
inline ContactResult evaluateContact(const ContactMaterial& mat, double Estar, double Gstar, double Rstar,
                                     double mStar, double delta, Vec n, Vec v, Vec& spring, double dt) noexcept {
  const double vn = dot(v, n);
  const double kn = contact::hertzStiffness(Estar, Rstar);
  const double fn = contact::normalForce(kn, std::sqrt(mStar * kn), mat.alphaN, delta, vn);
  Vec f{-fn * n.x, -fn * n.y, -fn * n.z};
  if (mat.friction <= 0.0) {
    spring = {0.0, 0.0, 0.0};
    return {f, {0.0, 0.0, 0.0}};
  }
  const Vec vt{v.x - vn * n.x, v.y - vn * n.y, v.z - vn * n.z};
  Vec s = projectSpring(spring, n);
  s = {s.x + vt.x * dt, s.y + vt.y * dt, s.z + vt.z * dt};
  const double ktPrime = contact::mindlinStiffness(Gstar, Rstar);
  const auto t = contact::tangentialForce(ktPrime, std::sqrt(mStar * ktPrime), mat.alphaT, mat.friction, delta,
                                          std::abs(fn), vt.x, vt.y, vt.z, s.x, s.y, s.z);
  spring = {t.dx, t.dy, t.dz};
  const Vec ft{t.fx, t.fy, t.fz};
  f = {f.x + ft.x, f.y + ft.y, f.z + ft.z};
  return {f, cross(n, ft)};
}

}  // namespace

void ContactForces::resize(std::size_t n) {
  for (auto& w : wallSpring)
    if (w.size() != n) w.resize(n);
}

void ContactForces::pairLoop(const ParticleState& s, NeighbourList& list, double dt, ContactStats& stats) {
  const std::size_t n = s.size();
  const auto& off = list.offsets();
  const auto& partner = list.partners();
  pairForce_.resize(partner.size());
  pairTorque_.resize(partner.size());
  const ContactMaterial& mat = config_.particle;
  const double Estar = contact::effectiveYoungs(mat.youngs_pa, mat.poisson, mat.youngs_pa, mat.poisson);
  const double Gstar = contact::effectiveShear(mat.youngs_pa, mat.poisson, mat.youngs_pa, mat.poisson);
  const auto& p = s.position;
  const auto& v = s.velocity;
  const auto& w = s.angularVelocity;
  std::uint64_t contacts = 0;
  double worst = 0.0;
#pragma omp parallel for if (n >= c_minParallelParticles) schedule(dynamic, 512) reduction(+ : contacts) reduction(max : worst)
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
      const std::uint32_t j = partner[k];
      const Vec d{p.x[j] - p.x[i], p.y[j] - p.y[i], p.z[j] - p.z[i]};
      const double dist2 = dot(d, d), rsum = s.radius[i] + s.radius[j];
      if (dist2 >= rsum * rsum) {
        list.touching[k] = 0;
        list.spring.x[k] = list.spring.y[k] = list.spring.z[k] = 0.0;  // contact open: forget
        continue;
      }
      list.touching[k] = 1;
      ++contacts;
      const double dist = std::sqrt(dist2);
      // Two centres at the same point: any normal will do; pick +z (tested: no NaN).
      const Vec nrm = dist > 0.0 ? Vec{d.x / dist, d.y / dist, d.z / dist} : Vec{0.0, 0.0, 1.0};
      const double delta = rsum - dist;
      worst = std::max(worst, delta / (2.0 * std::min(s.radius[i], s.radius[j])));
      // v_ij = v_i - v_j + (R_i w_i + R_j w_j) x n   (physics.md 2.1)
      const Vec rw{s.radius[i] * w.x[i] + s.radius[j] * w.x[j], s.radius[i] * w.y[i] + s.radius[j] * w.y[j],
                   s.radius[i] * w.z[i] + s.radius[j] * w.z[j]};
      const Vec spin = cross(rw, nrm);
      const Vec vij{v.x[i] - v.x[j] + spin.x, v.y[i] - v.y[j] + spin.y, v.z[i] - v.z[j] + spin.z};
      const double Rstar = s.radius[i] * s.radius[j] / rsum;
      const double mStar = s.mass[i] * s.mass[j] / (s.mass[i] + s.mass[j]);
      Vec spring{list.spring.x[k], list.spring.y[k], list.spring.z[k]};
      const ContactResult r = evaluateContact(mat, Estar, Gstar, Rstar, mStar, delta, nrm, vij, spring, dt);
      list.spring.x[k] = spring.x;
      list.spring.y[k] = spring.y;
      list.spring.z[k] = spring.z;
      pairForce_.x[k] = r.force.x;
      pairForce_.y[k] = r.force.y;
      pairForce_.z[k] = r.force.z;
      pairTorque_.x[k] = r.nCrossFt.x;
      pairTorque_.y[k] = r.nCrossFt.y;
      pairTorque_.z[k] = r.nCrossFt.z;
    }
  }
  stats.pairContacts = contacts;
  stats.maxOverlapFraction = worst;
}

void ContactForces::gather(const ParticleState& s, const NeighbourList& list, double dt, Vec3Array& force,
                           Vec3Array& torque, ContactStats& stats) {
  const std::size_t n = s.size();
  const auto& off = list.offsets();
  const auto& roff = list.reverseOffsets();
  const auto& rpair = list.reversePairs();
  const ContactMaterial& wm = config_.wall;
  const ContactMaterial& pm = config_.particle;
  const double Estar = contact::effectiveYoungs(pm.youngs_pa, pm.poisson, wm.youngs_pa, wm.poisson);
  const double Gstar = contact::effectiveShear(pm.youngs_pa, pm.poisson, wm.youngs_pa, wm.poisson);
  const double Rw = config_.bedRadius_m, H = config_.domainHeight_m;
  const bool lid = config_.lid;
  const auto& p = s.position;
  const auto& v = s.velocity;
  const auto& w = s.angularVelocity;
  std::uint64_t wallContacts = 0;
  double worst = 0.0;
#pragma omp parallel for if (n >= c_minParallelParticles) schedule(static) reduction(+ : wallContacts) reduction(max : worst)
  for (std::size_t i = 0; i < n; ++i) {
    // Pairs in a fixed order: as i (ascending j), then as j (ascending pair index).
    double fx = 0, fy = 0, fz = 0, tx = 0, ty = 0, tz = 0;
    for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
      if (!list.touching[k]) continue;
      fx += pairForce_.x[k]; fy += pairForce_.y[k]; fz += pairForce_.z[k];
      tx += pairTorque_.x[k]; ty += pairTorque_.y[k]; tz += pairTorque_.z[k];
    }
    for (std::uint32_t r = roff[i]; r < roff[i + 1]; ++r) {
      const std::uint32_t k = rpair[r];
      if (!list.touching[k]) continue;
      fx -= pairForce_.x[k]; fy -= pairForce_.y[k]; fz -= pairForce_.z[k];
      tx += pairTorque_.x[k]; ty += pairTorque_.y[k]; tz += pairTorque_.z[k];
    }
    const double Ri = s.radius[i];
    tx *= Ri; ty *= Ri; tz *= Ri;  // T = R n x F_t for both partners (physics.md 2.4)

    // Walls (physics.md 3): m* = m_i, R* = R_i, each wall its own spring.
    const double rc = std::sqrt(p.x[i] * p.x[i] + p.y[i] * p.y[i]);
    const double deltaWall[wallCount] = {rc + Ri - Rw, Ri - p.z[i], lid ? p.z[i] + Ri - H : -1.0};
    for (int wall = 0; wall < wallCount; ++wall) {
      Vec3Array& ws = wallSpring[wall];
      const double delta = deltaWall[wall];
      if (delta <= 0.0 || (wall == wallCylinder && rc < 1e-12)) {
        ws.x[i] = ws.y[i] = ws.z[i] = 0.0;
        continue;
      }
      ++wallContacts;
      worst = std::max(worst, delta / (2.0 * Ri));
      const Vec nrm = wall == wallCylinder ? Vec{p.x[i] / rc, p.y[i] / rc, 0.0}
                      : wall == wallPlate  ? Vec{0.0, 0.0, -1.0}
                                           : Vec{0.0, 0.0, 1.0};
      const Vec spin = cross(Vec{Ri * w.x[i], Ri * w.y[i], Ri * w.z[i]}, nrm);
      const Vec vc{v.x[i] + spin.x, v.y[i] + spin.y, v.z[i] + spin.z};  // wall at rest
      Vec spring{ws.x[i], ws.y[i], ws.z[i]};
      const ContactResult r = evaluateContact(wm, Estar, Gstar, Ri, s.mass[i], delta, nrm, vc, spring, dt);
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
  ContactStats stats;
  pairLoop(s, list, dt, stats);
  gather(s, list, dt, force, torque, stats);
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
