// DEM states on disk: the packed bed (`simulate --pack`), initial states (`particles.from_file`)
// and checkpoints (`--checkpoint` / `--restart`).
//
// State file:  root attrs format = "fluidbed-mr state", format_version = 1, complete, time_s;
//              /state/position, /state/velocity, /state/angular_velocity (N, 3); /particles/radius (N);
//              /state/id (N): row i holds particle id[i] (the DEM keeps rows in a spatial order;
//              absent = 0..N-1, as in files made by other tools)
// Checkpoint:  a state file plus /checkpoint: attrs step, history_depth, integrator, time_step_s;
//              AB3 history accel1, accel2, vel1, vel2, alpha1, alpha2 (N, 3); tangential springs
//              pair_i, pair_j (M) and pair_spring (M, 3); wall_spring_<wall> (N, 3); in a coupled run
//              fluid_state (the gas solver's and the coupling's state, FluidCoupling::saveState);
//              /stream: the published stream's position (common/checkpoint_file.h), so that a
//              restart numbers its messages on from there. Each checkpoint keeps the one it
//              replaces as NAME.previous.h5.
// particles.from_file also accepts a recording (simulate --record): its last frame, at rest in w.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "common/h5.h"
#include "common/message.h"
#include "simulate/dem/dem_system.h"

namespace fbmr {
class Scene;
struct Provenance;
}  // namespace fbmr

namespace fbmr::dem {

inline constexpr h5::FileFormat c_stateFormat{"fluidbed-mr state", 1, "state file"};

// Writes positions, velocities, angular velocities and radii (and, if `system` is given, the full
// checkpoint) to PATH atomically.
// fluidState: the gas and coupling state of a coupled run (stored as /checkpoint/fluid_state);
// stream: where the published stream stands (checkpoints only).
void writeState(const std::string& path, const ParticleState& state, const Scene& scene,
                const Provenance& provenance, const DemSystem* checkpointOf = nullptr,
                std::span<const double> fluidState = {}, const StreamPosition* stream = nullptr);
// The same into an output opened earlier (its PATH.partial held since before the work), committed.
void writeState(h5::OutputFile& out, const ParticleState& state, const Scene& scene, const Provenance& provenance,
                const DemSystem* checkpointOf = nullptr, std::span<const double> fluidState = {},
                const StreamPosition* stream = nullptr);

// Reads an initial state (state file or recording); masses from the density.
ParticleState readInitialState(const std::string& path, double density_kg_m3);

// Restores a checkpoint into a system built from readCheckpointState with Ordering::keepOrder:
// history, springs, step, time.
// Throws IoError if the file is not a checkpoint or does not match the scene (count, integrator, dt).
void restoreCheckpoint(const std::string& path, DemSystem& system);
ParticleState readCheckpointState(const std::string& path, double density_kg_m3);
// The /checkpoint/fluid_state of a coupled run's checkpoint; empty for a DEM-only checkpoint.
std::vector<double> readCheckpointFluidState(const std::string& path);
// The stream position stored with a checkpoint; nullopt for a checkpoint without one.
std::optional<StreamPosition> readCheckpointStream(const std::string& path);

}  // namespace fbmr::dem
