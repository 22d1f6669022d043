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
//              the group coupling (the gas coupling's named datasets, dem/checkpoint_part.h);
//              /stream: the published stream's position (common/checkpoint_file.h), so that a
//              restart numbers its messages on from there. Each checkpoint keeps the one it
//              replaces as NAME.previous.h5.
// particles.from_file also accepts a recording (simulate --record): its last frame, at rest in w.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "common/checkpoint_file.h"
#include "common/h5.h"
#include "common/message.h"
#include "simulate/dem/checkpoint_part.h"
#include "simulate/dem/dem_system.h"

namespace fbmr {
class Scene;
struct Provenance;
}  // namespace fbmr

namespace fbmr::dem {

inline constexpr h5::FileFormat c_stateFormat{"fluidbed-mr state", 1, "state file"};

// Writes positions, velocities, angular velocities and radii (and, if `system` is given, the full
// checkpoint) to PATH atomically.
// coupled: the gas coupling of a coupled run, which saves itself into /checkpoint/coupling;
// stream: where the published stream stands (checkpoints only); outputs: the run loop's sums
// between outputs (the frame means under way), saved into /checkpoint/output; point: whether
// the checkpoint is a checkpoint message's or the run's end (common/checkpoint_file.h).
void writeState(const std::string& path, const ParticleState& state, const Scene& scene, const Provenance& provenance,
                const DemSystem* checkpointOf = nullptr, const CheckpointPart* coupled = nullptr,
                const StreamPosition* stream = nullptr, const CheckpointPart* outputs = nullptr,
                CheckpointPoint point = CheckpointPoint::message);
// The same into an output opened earlier (its PATH.partial held since before the work), committed.
void writeState(h5::OutputFile& out, const ParticleState& state, const Scene& scene, const Provenance& provenance,
                const DemSystem* checkpointOf = nullptr, const CheckpointPart* coupled = nullptr,
                const StreamPosition* stream = nullptr, const CheckpointPart* outputs = nullptr,
                CheckpointPoint point = CheckpointPoint::message);

// Reads an initial state (state file or recording); masses from the density.
ParticleState readInitialState(const std::string& path, double density_kg_m3);

// Restores a checkpoint into a system built from readCheckpointState with Ordering::keepOrder:
// history, springs, step, time.
// Throws IoError if the file is not a checkpoint or does not match the scene (count, integrator, dt).
void restoreCheckpoint(const std::string& path, DemSystem& system);
ParticleState readCheckpointState(const std::string& path, double density_kg_m3);
// Restores the coupled part of a checkpoint (/checkpoint/coupling) into `coupled`; for a DEM-only
// run (coupled null) checks that the checkpoint has none. IoError if the checkpoint and the run
// disagree on being coupled, and for a checkpoint of an older version (its gas and coupling in one
// position-serialised /checkpoint/fluid_state), which has to be rerun.
void restoreCheckpointPart(const std::string& path, CheckpointPart* coupled);
// Restores /checkpoint/output into `outputs`; false (nothing restored) for a checkpoint without it.
bool restoreOutputPart(const std::string& path, CheckpointPart& outputs);
// The stream position stored with a checkpoint; nullopt for a checkpoint without one.
std::optional<StreamPosition> readCheckpointStream(const std::string& path);

}  // namespace fbmr::dem
