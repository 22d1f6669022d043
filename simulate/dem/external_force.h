// Forces from outside the contact model (drag, pressure gradient, ...) plug in here, so the fluid
// coupling adds itself without touching the contact code.
#pragma once

#include <span>

#include "simulate/dem/particle_state.h"

namespace fbmr::dem {

// A force per particle (N), one value per row.
struct ParticleForces {
  std::span<const double> x_N, y_N, z_N;
  bool empty() const noexcept { return x_N.empty(); }
};

// A force field on the particles. The DEM asks each model for its force once per step, before the
// contacts, and adds it to each particle in its pass over the particles (models in the order they
// were added, then the contacts: a fixed order, the same bits for any thread count).
class ExternalForce {
 public:
  virtual ~ExternalForce() = default;
  // This model's force on each particle (N) at the state's current time, one value per row (the
  // state's size), valid until the next call.
  virtual ParticleForces forces(const ParticleState& state) = 0;
  // Whether the DEM may reorder the particles' rows before the next call: true only if this
  // model carries no per-row data from this call to the next (or rebuilds it on the next call).
  // The DEM re-sorts rows for locality every contact.sort_interval_steps steps where all agree.
  virtual bool rowsMayBeReordered() const = 0;
};

}  // namespace fbmr::dem
