// Forces from outside the contact model (drag, pressure gradient, ...) plug in here, so the fluid
// coupling adds itself without touching the contact code.
#pragma once

#include <span>

#include "simulate/dem/particle_state.h"

namespace fbmr::dem {

// A force per particle (N), one value per row, that the integrator adds itself.
struct DeferredForce {
  std::span<const double> x_N, y_N, z_N;
  bool empty() const noexcept { return x_N.empty(); }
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
  // Optional: a model that forms its per-particle force in addForces may let the integrator add
  // it in the pass over the particles that it makes anyway (where the forces are in hand: one
  // stream of the arrays per step instead of two). The DEM asks once, when the model is added; a
  // model that agrees (returns true) leaves its force out of addForces from then on, and
  // deferredForce() returns it, valid from each addForces until the next.
  virtual bool deferForce() { return false; }
  virtual DeferredForce deferredForce() const { return {}; }
};

}  // namespace fbmr::dem
