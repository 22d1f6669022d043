#include "simulate/dem/contact_forces.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "simulate/dem/contact/evaluate_contact.h"
#include "simulate/dem/pair_kernel.h"

namespace fbmr::dem {

namespace {

// True if every particle has the same radius and mass: the pair constants are then computed once.
bool monodisperse(const ParticleState& s) noexcept {
  for (std::size_t i = 1; i < s.size(); ++i)
    if (s.radius[i] != s.radius[0] || s.mass[i] != s.mass[0]) return false;
  return true;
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
  const std::size_t n = s.size(), pairs = list.pairCount();
  pairResult_.resize(c_pairRecord * pairs);
  const ContactMaterial& mat = config_.particle;
  PairKernelArgs a{};
  a.px = s.position.x.data(); a.py = s.position.y.data(); a.pz = s.position.z.data();
  a.vx = s.velocity.x.data(); a.vy = s.velocity.y.data(); a.vz = s.velocity.z.data();
  a.wx = s.angularVelocity.x.data(); a.wy = s.angularVelocity.y.data(); a.wz = s.angularVelocity.z.data();
  a.radius = s.radius.data(); a.mass = s.mass.data();
  a.row = list.rows().data(); a.partner = list.partners().data();
  a.sx = list.spring.x.data(); a.sy = list.spring.y.data(); a.sz = list.spring.z.data();
  a.touching = list.touching.data();
  a.result = pairResult_.data();
  a.material = mat;
  a.Estar_pa = contact::effectiveYoungs(mat.youngs_pa, mat.poisson, mat.youngs_pa, mat.poisson);
  a.Gstar_pa = contact::effectiveShear(mat.youngs_pa, mat.poisson, mat.youngs_pa, mat.poisson);
  a.dt_s = dt;
  a.mono = monodisperse_ == 1;
  a.monoK = n ? pairConstants(a.Estar_pa, a.Gstar_pa, 0.5 * s.radius[0], 0.5 * s.mass[0]) : PairConstants{0, 0, 0, 0};
  a.monoRadius_m = n ? s.radius[0] : 0.0;
  // Fixed blocks of pairs, split statically: each thread gets a contiguous run of pairs.
  constexpr std::size_t block = 2048;
  const std::size_t blocks = (pairs + block - 1) / block;
  std::uint64_t contacts = 0;
  double worst = 0.0;
#pragma omp parallel for if (n >= c_minParallelParticles) schedule(static) reduction(+ : contacts) reduction(max : worst)
  for (std::size_t b = 0; b < blocks; ++b) {
    const PairKernelTally t = evaluatePairs(a, b * block, std::min(pairs, (b + 1) * block));
    contacts += t.contacts;
    worst = std::max(worst, t.maxOverlapFraction);
  }
  stats.pairContacts = contacts;
  stats.maxOverlapFraction = worst;
}

void ContactForces::gather(const ParticleState& s, const NeighbourList& list, double dt, Vec3Array& force,
                           Vec3Array& torque, ContactStats& stats) {
  const std::size_t n = s.size();
  const std::uint32_t* __restrict roff = list.reverseOffsets().data();
  const std::uint32_t* __restrict rpair = list.reversePairs().data();
  const std::uint32_t* __restrict off = list.offsets().data();
  const double* __restrict pr = pairResult_.data();  // [Fx Fy Fz Tx Ty Tz] per pair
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
    // Pairs in a fixed order: as i (ascending j), then as j (ascending pair index): the sums do
    // not depend on the thread count. Pairs not touching hold exact zeros.
    double fx = 0.0, fy = 0.0, fz = 0.0, tx = 0.0, ty = 0.0, tz = 0.0;
    for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
      const double* q = pr + c_pairRecord * k;
      fx += q[0]; fy += q[1]; fz += q[2];
      tx += q[3]; ty += q[4]; tz += q[5];
    }
    for (std::uint32_t r = roff[i]; r < roff[i + 1]; ++r) {
      const double* q = pr + c_pairRecord * rpair[r];
      fx -= q[0]; fy -= q[1]; fz -= q[2];
      tx += q[3]; ty += q[4]; tz += q[5];
    }
    const double Ri = s.radius[i];
    tx *= Ri; ty *= Ri; tz *= Ri;  // T = R n x F_t for both partners (physics.md 2.4)

    // Walls (physics.md 3): m* = m_i, R* = R_i, each wall its own spring. Most particles touch
    // no wall and had no wall spring: then the loop below would do nothing, so skip it (and the
    // root). Clear of the cylinder is tested on rc^2 with a 1 % margin, far beyond rounding.
    const double xi = p.x[i], yi = p.y[i], zi = p.z[i], inner = Rw - Ri;
    const bool clear = wallTouching[i] == 0 && inner > 0.0 && xi * xi + yi * yi < 0.98 * inner * inner &&
                       Ri - zi <= 0.0 && (!lid || zi + Ri - H <= 0.0);
    if (!clear) {
      const double rc = std::sqrt(xi * xi + yi * yi);
      const double deltaWall[wallCount] = {rc + Ri - Rw, Ri - zi, lid ? zi + Ri - H : -1.0};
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
        const Vec nrm = wall == wallCylinder ? Vec{xi / rc, yi / rc, 0.0}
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
