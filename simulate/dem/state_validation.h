// Checks on particle states as they enter the DEM from a file (state file, recording's last
// frame, checkpoint): every value the neighbour list and the integrator will use must be finite,
// every radius positive, every centre inside the domain. A NaN or a 1e300 coordinate turned into a
// cell index is undefined behaviour, so it is refused here, with one line naming the file, the
// dataset, the particle and the value (InputError).
#pragma once

#include <string>

#include "simulate/dem/particle_state.h"

namespace fbmr::dem {

// Where the arrays of a state came from, for messages.
struct StateDatasets {
  const char* position;
  const char* velocity;
  const char* angularVelocity;  // nullptr where the file has none (a recording)
  const char* radius;
};
inline constexpr StateDatasets c_stateFileDatasets{"/state/position", "/state/velocity", "/state/angular_velocity",
                                                   "/particles/radius"};
inline constexpr StateDatasets c_recordingDatasets{"/frames/position (last frame)", "/frames/velocity (last frame)",
                                                   nullptr, "/particles/radius"};

// The domain the centres must lie in: the same bound as the DEM's escape check,
// x^2 + y^2 < (R + r)^2 and -r < z < H + r (bed.diameter_m / 2, bed.height_m).
struct StateBounds {
  double bedRadius_m = 0.0;
  double domainHeight_m = 0.0;
};

// Finite positions, velocities and angular velocities, radius > 0. InputError on the first bad value.
void validateStateValues(const ParticleState& s, const std::string& path, const StateDatasets& datasets);

// Every centre inside `bounds` (after validateStateValues). InputError on the first outside.
void validateStateInDomain(const ParticleState& s, const std::string& path, const StateDatasets& datasets,
                           const StateBounds& bounds);

// Both checks: what every reader of particle states calls on what it read.
void validateParticleState(const ParticleState& s, const std::string& path, const StateDatasets& datasets,
                           const StateBounds& bounds);

// The datasets particles.from_file's state came from: a recording's or a state file's.
const StateDatasets& initialStateDatasets(const std::string& path);

}  // namespace fbmr::dem
