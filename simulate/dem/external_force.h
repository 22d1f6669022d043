// Forces from outside the contact model (drag, pressure gradient, ...) plug in here, so the fluid
// coupling of issue 5 adds itself without touching the contact code.
#pragma once

#include <span>

#include "simulate/dem/particle_state.h"

namespace fbmr::dem {

// A per-particle force linear in the particle's own velocity, F_i = c_i - k_i v_i (N), with
// c_i in N and k_i in kg/s: a drag with a frozen drag factor and gas velocity, plus any frozen part.
struct LinearVelocityForce {
  std::span<const double> k_kg_s, cx_N, cy_N, cz_N;
  bool empty() const noexcept { return k_kg_s.empty(); }
};

class ExternalForce {
 public:
  virtual ~ExternalForce() = default;
  // Adds this model's force on each particle (N) to `force`, at the state's current time.
  virtual void addForces(const ParticleState& state, Vec3Array& force) = 0;
  // Whether the DEM may reorder the particles' rows before the next addForces: true only if this
  // model carries no per-row data from this call to the next (or rebuilds it on the next call).
  // The DEM re-sorts rows for locality every contact.sort_interval_steps steps where all agree.
  virtual bool rowsMayBeReordered() const = 0;
  // Optional: a model whose force is (or has a part) F_i = c_i - k_i v_i may let the integrator add
  // that part in its own pass over the particles, where the velocities and forces are in hand
  // anyway (one stream of the arrays per step instead of two). The DEM asks once, when the model
  // is added: a model that agrees (returns true) leaves the part out of addForces from then on,
  // and linearForce() returns it, for the velocities of the state given to the last addForces.
  virtual bool deferLinearForce() { return false; }
  virtual LinearVelocityForce linearForce() const { return {}; }
};

}  // namespace fbmr::dem
