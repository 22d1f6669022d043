// One DEM time step (docs/physics.md 1, 6): neighbour list, contact and external forces, then the
// integrator (AB3 with Euler and AB2 start-up, or velocity Verlet). Checks for instability after
// every step and stops with an InstabilityError that names the particle, the step and the cause.
#pragma once

#include <algorithm>
#include <iterator>
#include <memory>
#include <vector>

#include "simulate/dem/contact_forces.h"
#include "simulate/dem/dem_config.h"
#include "simulate/dem/external_force.h"
#include "simulate/dem/neighbour_list.h"
#include "simulate/dem/particle_state.h"

namespace fbmr::dem {

struct DemDiagnostics {
  double kineticEnergy_j = 0.0;      // translational + rotational
  double maxOverlapFraction = 0.0;   // largest overlap / diameter this step
  double contactsPerParticle = 0.0;  // 2 * pair contacts / N  (+ wall contacts / N)
  double maxSpeed_m_s = 0.0;
  Vec momentum_kg_m_s = {0.0, 0.0, 0.0};  // sum_i m_i v_i
  double weight_N = 0.0;                  // sum_i m_i g
  std::uint64_t neighbourBuilds = 0;
  std::uint64_t rowSorts = 0;         // re-sorts of the rows by position (contact.sort_interval_steps)
  std::uint64_t farPairContacts = 0;  // touching pairs beyond their block's reach this step (serial)
};

// The total forces on the particles of one step (N), the ones that advanced the state that step:
// each wall's contact force (docs/physics.md 3) and the external models' force (the gas: drag +
// pressure gradient + the drag response handed on, docs/physics.md 5.6). The pair forces cancel in
// pairs and gravity is -W e_z, so with F_k = external + sum of walls at step k, over the steps
// k0..k1-1 of an interval h sum_k (F_k - W e_z) = P(k1) - P(k0) up to the integrator's end terms
// (AB3, docs/physics.md 6.1: sum_i m_i h [11 (a_k1-1 - a_k0-1) - 5 (a_k1-2 - a_k0-2)] / 12). Each sum
// runs over fixed chunks of rows added in chunk order: the same bits for any thread count.
struct ParticleForceTotals {
  Vec wall_N[wallCount] = {};
  Vec external_N = {0.0, 0.0, 0.0};
};

// Where the wall time goes (the benchmark's profile: pair, neighbour, integrate).
struct DemTimings {
  double neighbour_s = 0, pair_s = 0, walls_s = 0, external_s = 0, integrate_s = 0, check_s = 0;
};

class DemSystem {
 public:
  // ordering = sortSpatially reorders the rows by cell (z, y, x) for cache locality; a restart
  // keeps the checkpoint's order (keepOrder), so that its sums run exactly as before.
  enum class Ordering { sortSpatially, keepOrder };
  DemSystem(const DemConfig& config, ParticleState state, Ordering ordering = Ordering::sortSpatially);

  // A model's force is added by the integrator, in its pass over the particles (external_force.h).
  void addExternalForce(ExternalForce* f) { external_.push_back(f); }
  void step();
  void run(std::uint64_t steps) {
    for (std::uint64_t k = 0; k < steps; ++k) step();
  }

  const ParticleState& state() const noexcept { return state_; }
  // (Whoever changes the state may move particles: the next step checks the list afresh.)
  ParticleState& mutableState() noexcept {
    rebuildKnown_ = false;
    return state_;
  }
  const DemConfig& config() const noexcept { return config_; }
  const NeighbourList& neighbours() const noexcept { return list_; }
  NeighbourList& mutableNeighbours() noexcept { return list_; }
  ContactForces& contacts() noexcept { return contacts_; }
  const ContactForces& contacts() const noexcept { return contacts_; }
  const ContactStats& lastContacts() const noexcept { return lastStats_; }
  // The forces of the last step (zeros before the first).
  ParticleForceTotals lastForceTotals() const noexcept {
    ParticleForceTotals t;
    std::copy(std::begin(lastStats_.wallForce_N), std::end(lastStats_.wallForce_N), std::begin(t.wall_N));
    t.external_N = lastExternalForce_N_;
    return t;
  }
  DemTimings timings() const noexcept {
    DemTimings t = timings_;
    t.pair_s = contacts_.pairSeconds;
    t.walls_s = contacts_.wallSeconds;
    return t;
  }
  // Diagnostics of the current state (sums in a fixed order).
  DemDiagnostics diagnostics() const;
  // Makes the neighbour list current (after a restart or a change of positions).
  void rebuildNeighbours() {
    list_.build(state_);
    rebuildKnown_ = false;
  }

 private:
  void computeForces();
  // Asks every external model for its force into external_N_ (their sum where there are several).
  void gatherExternalForces();
  void integrateAb3();
  void finishAb3Pass(std::size_t escapedRow, bool rebuildDue);
  void kick(double fraction);  // v += fraction h a, w += fraction h alpha (velocity Verlet)
  void drift();                // x += h v
  void storeAccelerations();
  // The first particle (row) with a non-finite state or outside the domain, or size() if none.
  std::size_t firstEscapedParticle() const;
  // Throws the InstabilityError for row `bad` (< size()) or for an overlap beyond the limit.
  void checkStability(std::size_t bad) const;
  // Re-sorts the rows by position (contact.sort_interval_steps) where every external force agrees.
  void sortRowsIfDue();

  DemConfig config_;
  ParticleState state_;
  NeighbourList list_;
  ContactForces contacts_;
  std::vector<ExternalForce*> external_;
  // The models' force for this step, as the integrator adds it: the one model's own arrays, or
  // externalSum_ where there are several (empty without models).
  ParticleForces external_N_;
  Vec3Array externalSum_;
  Vec3Array force_, torque_;
  ContactStats lastStats_;
  Vec lastExternalForce_N_ = {0.0, 0.0, 0.0};
  // Per chunk of rows of the AB3 pass: its wall tally and its sum of the deferred external force.
  std::vector<WallTally> chunkWalls_;
  std::vector<Vec> chunkExternal_;
  DemTimings timings_;
  bool verletPrimed_ = false;
  // Set by the AB3 pass, which also checks each particle's displacement and escape on the way:
  // whether the list must be rebuilt before the next forces (valid while rebuildKnown_), whether
  // force_ and torque_ already hold zeros, and the first escaped row (size() if none).
  bool rebuildKnown_ = false, rebuildDue_ = false, forcesZero_ = false;
  // Set by computeForces where the AB3 pass runs the pair blocks itself (ContactForces::beginPairs).
  bool fusedPairs_ = false;
  std::uint64_t rowSorts_ = 0;
  std::size_t escapedRow_ = 0;
};

}  // namespace fbmr::dem
