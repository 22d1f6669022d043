// The contact loops: particle pairs (from the neighbour list) and particle-wall contacts,
// gathered into per-particle force and torque in a fixed order (deterministic for any thread
// count). The laws themselves are in contact/hertz_tsuji.h.
#pragma once

#include <cstdint>

#include "simulate/dem/dem_config.h"
#include "simulate/dem/neighbour_list.h"
#include "simulate/dem/particle_state.h"

namespace fbmr::dem {

// Wall identifiers, also the index of each wall's tangential spring per particle.
enum Wall : int { wallCylinder = 0, wallPlate = 1, wallLid = 2, wallCount = 3 };

struct ContactStats {
  std::uint64_t pairContacts = 0;
  std::uint64_t wallContacts = 0;
  double maxOverlapFraction = 0.0;  // largest overlap / smaller diameter
};

// The contact with the largest overlap fraction, for error messages (serial; used on failure).
struct WorstContact {
  std::uint32_t i = 0;
  std::int64_t j = -1;   // partner particle, or -1 - wall for a wall contact
  double overlapFraction = 0.0;
};
WorstContact findWorstContact(const ParticleState& s, const NeighbourList& list, const DemConfig& config);

class ContactForces {
 public:
  explicit ContactForces(const DemConfig& config) : config_(config) {}

  // Computes contact forces and torques on every particle (N, N m) into force / torque, updating the
  // tangential springs (pair springs in `list`, wall springs here) by v_t dt. External forces
  // already in `force` are kept (they are added to, not overwritten).
  ContactStats compute(const ParticleState& s, NeighbourList& list, double dt, Vec3Array& force, Vec3Array& torque);

  // Wall time spent in the pair loop and in the gather (+ walls) loop, s.
  double pairSeconds = 0.0, gatherSeconds = 0.0;

  // Tangential springs of the wall contacts, [wall][particle] (m); saved in checkpoints. After
  // setting them from outside (a restart) call wallSpringsChanged().
  Vec3Array wallSpring[wallCount];
  void wallSpringsChanged();
  void resize(std::size_t n);

 private:
  void pairLoop(const ParticleState& s, NeighbourList& list, double dt, ContactStats& stats);
  void gather(const ParticleState& s, const NeighbourList& list, double dt, Vec3Array& force, Vec3Array& torque,
              ContactStats& stats);

  DemConfig config_;
  int monodisperse_ = -1;
  std::vector<std::uint8_t> wallTouching_;  // per particle: bit w set while touching wall w  // -1: not yet known for this particle set; radii never change in a run
  // Per pair of the half list (zero where not touching), one record each (pair_kernel.h): the
  // force on i (N) and n x F_t (N; torque / radius, the same for i and j). The gather sums them
  // per particle.
  std::vector<double> pairResult_;
};

}  // namespace fbmr::dem
