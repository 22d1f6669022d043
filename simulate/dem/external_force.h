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
};

}  // namespace fbmr::dem
