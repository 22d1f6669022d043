// Forces from outside the contact model (drag, pressure gradient, ...) plug in here, so the fluid
// coupling of issue 5 adds itself without touching the contact code.
#pragma once

#include "simulate/dem/particle_state.h"

namespace fbmr::dem {

class ExternalForce {
 public:
  virtual ~ExternalForce() = default;
  // Adds this model's force on each particle (N) to `force`, at the state's current time.
  virtual void addForces(const ParticleState& state, Vec3Array& force) = 0;
  // Whether the DEM may reorder the particles' rows before the next addForces: true only if this
  // model carries no per-row data from this call to the next (or rebuilds it on the next call).
  // The DEM re-sorts rows for locality every contact.sort_interval_steps steps where all agree.
  virtual bool rowsMayBeReordered() const = 0;
};

}  // namespace fbmr::dem
