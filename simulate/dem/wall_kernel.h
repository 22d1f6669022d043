// The particle-wall contacts of one particle (docs/physics.md 3): the cylinder wall, the distributor
// plate and the optional lid, each with its own tangential spring per particle (m* = m_i,
// R* = R_i, the wall at rest). One function per particle, so that a loop over particles can do
// the walls and the integration in one pass (dem_system.cpp); ContactForces::walls is the plain
// loop. Made by ContactForces::wallKernel(), which owns the springs.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "simulate/dem/contact/contact_laws.h"
#include "simulate/dem/contact/evaluate_contact.h"
#include "simulate/dem/particle_state.h"

namespace fbmr::dem {

// Wall identifiers, also the index of each wall's tangential spring per particle.
enum Wall : int { wallCylinder = 0, wallPlate = 1, wallLid = 2, wallCount = 3 };

// Wall contacts counted, the largest overlap / diameter and each wall's total force on the
// particles (N), per chunk of rows; the caller adds the chunks' tallies in chunk order (merge), so
// that the totals do not depend on the thread count.
struct WallTally {
  std::uint64_t contacts = 0;
  double worstOverlapFraction = 0.0;
  Vec force_N[wallCount] = {};

  void merge(const WallTally& o) noexcept {
    contacts += o.contacts;
    worstOverlapFraction = std::max(worstOverlapFraction, o.worstOverlapFraction);
    for (int w = 0; w < wallCount; ++w) {
      force_N[w].x += o.force_N[w].x;
      force_N[w].y += o.force_N[w].y;
      force_N[w].z += o.force_N[w].z;
    }
  }
};

struct WallKernel {
  ContactMaterial material;   // of the wall contact
  PairConstants monoK;        // the pair constants (of material.law) when every particle is alike
  double Estar_pa, Gstar_pa;  // of the particle-wall pair
  double bedRadius_m, height_m, dt_s;
  bool lid, mono;
  const double* mass;                                     // kg, per particle (polydisperse only)
  double *sx[wallCount], *sy[wallCount], *sz[wallCount];  // springs (m), per wall and particle
  std::uint8_t* touching;                                 // per particle: bit w set while touching wall w

  // True if particle i touches no wall and had no wall spring: its walls would then do nothing.
  // Clear of the cylinder is tested on rc^2 with a 1 % margin, far beyond rounding.
  [[gnu::always_inline]] inline bool clear(std::size_t i, double x, double y, double z, double Ri) const noexcept {
    const double inner = bedRadius_m - Ri;
    return touching[i] == 0 && inner > 0.0 && x * x + y * y < 0.98 * inner * inner && Ri - z <= 0.0 &&
           (!lid || z + Ri - height_m <= 0.0);
  }

  // Adds particle i's wall forces (N) to f and n x F_t R_i (N m) to t, updating its springs (for a
  // particle that is not clear(); on a clear one it would do nothing).
  [[gnu::always_inline]] inline void add(std::size_t i, const Vec& x, const Vec& v, const Vec& w, double Ri, Vec& f,
                                         Vec& t, WallTally& tally) const {
    const double rc = std::sqrt(x.x * x.x + x.y * x.y);
    const double deltaWall[wallCount] = {rc + Ri - bedRadius_m, Ri - x.z, lid ? x.z + Ri - height_m : -1.0};
    for (int wall = 0; wall < wallCount; ++wall) {
      const double delta = deltaWall[wall];
      const auto bit = static_cast<std::uint8_t>(1u << wall);
      if (delta <= 0.0 || (wall == wallCylinder && rc < 1e-12)) {
        if (touching[i] & bit) {  // the contact just opened: forget its spring
          touching[i] &= static_cast<std::uint8_t>(~bit);
          sx[wall][i] = sy[wall][i] = sz[wall][i] = 0.0;
        }
        continue;
      }
      touching[i] |= bit;
      ++tally.contacts;
      tally.worstOverlapFraction = std::max(tally.worstOverlapFraction, delta / (2.0 * Ri));
      const Vec nrm = wall == wallCylinder ? Vec{x.x / rc, x.y / rc, 0.0}
                      : wall == wallPlate  ? Vec{0.0, 0.0, -1.0}
                                           : Vec{0.0, 0.0, 1.0};
      const Vec spin = cross(Vec{Ri * w.x, Ri * w.y, Ri * w.z}, nrm);
      const Vec vc{v.x + spin.x, v.y + spin.y, v.z + spin.z};
      Vec spring{sx[wall][i], sy[wall][i], sz[wall][i]};
      const ContactResult r = withContactLaw(material.law, [&](auto law) {
        using Law = decltype(law);
        const PairConstants k = mono ? monoK : Law::pairConstants(material, Estar_pa, Gstar_pa, Ri, mass[i]);
        return evaluateContact<Law>(material, k, delta, nrm, vc, spring, dt_s);
      });
      sx[wall][i] = spring.x;
      sy[wall][i] = spring.y;
      sz[wall][i] = spring.z;
      f.x += r.force.x;
      f.y += r.force.y;
      f.z += r.force.z;
      tally.force_N[wall].x += r.force.x;
      tally.force_N[wall].y += r.force.y;
      tally.force_N[wall].z += r.force.z;
      t.x += Ri * r.nCrossFt.x;
      t.y += Ri * r.nCrossFt.y;
      t.z += Ri * r.nCrossFt.z;
    }
  }

  // Rows [begin, end): `torque` holds the pair sums of n x F_t, which become torques (times R_i,
  // docs/physics.md 2.4); then the walls of each row that is not clear() are added to its force
  // and torque. (In sub-chunks: the scaling and the clear test run over every row, the walls
  // over the few rows near one.)
  void addRows(const ParticleState& s, std::size_t begin, std::size_t end, Vec3Array& force, Vec3Array& torque,
               WallTally& tally) const {
    const auto& p = s.position;
    const auto& v = s.velocity;
    const auto& w = s.angularVelocity;
    constexpr std::size_t c_subChunk = 64;
    std::uint32_t near[c_subChunk];
    for (std::size_t c = begin; c < end; c += c_subChunk) {
      const std::size_t last = std::min(end, c + c_subChunk);
      std::size_t count = 0;
      for (std::size_t i = c; i < last; ++i) {
        const double Ri = s.radius[i];
        torque.x[i] = Ri * torque.x[i];
        torque.y[i] = Ri * torque.y[i];
        torque.z[i] = Ri * torque.z[i];
        near[count] = static_cast<std::uint32_t>(i);  // (branch-free append)
        count += clear(i, p.x[i], p.y[i], p.z[i], Ri) ? 0 : 1;
      }
      for (std::size_t k = 0; k < count; ++k) {
        const std::size_t i = near[k];
        Vec f{force.x[i], force.y[i], force.z[i]}, t{torque.x[i], torque.y[i], torque.z[i]};
        add(i, Vec{p.x[i], p.y[i], p.z[i]}, Vec{v.x[i], v.y[i], v.z[i]}, Vec{w.x[i], w.y[i], w.z[i]}, s.radius[i], f, t,
            tally);
        force.x[i] = f.x;
        force.y[i] = f.y;
        force.z[i] = f.z;
        torque.x[i] = t.x;
        torque.y[i] = t.y;
        torque.z[i] = t.z;
      }
    }
  }
};

}  // namespace fbmr::dem
