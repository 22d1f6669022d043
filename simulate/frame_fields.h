// The per-frame fields a DEM recording holds beyond the frame message (docs/formats.md,
// "Recordings"), chosen by the scene's output.frames.* keys (each off by default: each costs disk).
// They are only recorded, never published, and read nothing back into the run, so the run's bits
// do not depend on them.
#pragma once

#include <vector>

#include "common/snapshot_file.h"
#include "simulate/dem/particle_state.h"

namespace fbmr {
class Scene;
namespace coupling {
class FluidCoupling;
}

struct FrameFieldChoice {
  bool angularVelocity = false;  // output.frames.angular_velocity
  bool contactForce = false;     // output.frames.contact_force
  bool gasForce = false;         // output.frames.gas_force (coupled runs)
  bool gas = false;              // output.frames.gas: the gas cells (coupled runs)
  bool any() const noexcept { return angularVelocity || contactForce || gasForce || gas; }
  // The keys of a DEM run; gas_force or gas set true in a scene without [fluid] is an InputError.
  static FrameFieldChoice fromScene(const Scene& scene);
};

// Gathers the chosen fields of the state in particle-id order and appends them to the recording.
class FrameFieldRecorder {
 public:
  // gas: the run's coupling, or null (DEM only). Writes the gas grid at once when choice.gas.
  FrameFieldRecorder(const FrameFieldChoice& choice, SnapshotFileWriter& recorder, const coupling::FluidCoupling* gas,
                     double gravity_m_s2);
  // After the frame message of `state` has been recorded.
  void record(const dem::ParticleState& state);

 private:
  FrameFieldChoice choice_;
  SnapshotFileWriter& recorder_;
  const coupling::FluidCoupling* gas_;
  double gravity_m_s2_;
  std::vector<double> angularVelocity_, contactForce_, gasForce_;
  std::vector<double> voidage_, pressure_, gasVelocity_;
};

}  // namespace fbmr
