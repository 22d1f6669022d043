// mrsim's checkpoints (docs/stream.md, "Checkpoints"): at every checkpoint message of the stream
// (between windows, so no window is half integrated) the whole acquisition is saved atomically
// with the stream position; a restarted mrsim loads it and expects the stream to continue there.
//
// State file: root attrs format = "fluidbed-mr mrsim state", format_version = 1, complete;
//   /scene, /provenance, /stream (common/checkpoint_file.h);
//   /acquisition: attrs excitations, particle_excitations, contributing, dropped_jump,
//     dropped_coil_crossing, outside_coil, particle_intervals, ignored_windows, last_window,
//     started; kspace_re, kspace_im (3 nz nx), line_visits (nz), flow_gradient_t_m (3),
//     signal_weight, aliased_weight (nz nx, or empty before the first excitation).
#pragma once

#include <optional>
#include <string>

#include "common/h5.h"
#include "common/message.h"
#include "common/scene.h"
#include "common/stage.h"
#include "mrsim/acquisition.h"

namespace fbmr::mr {

inline constexpr h5::FileFormat c_acquisitionStateFormat{"fluidbed-mr mrsim state", 1, "mrsim state"};

// Writes the acquisition and the stream position to path atomically (the previous state kept).
void saveAcquisitionState(const std::string& path, const Acquisition& acquisition, const Scene& scene,
                          const Provenance& provenance, const StreamPosition& position);
// Loads a state into a freshly built acquisition of the same scene; returns its stream position.
// IoError naming the file if it belongs to another scene or its arrays do not fit the grid.
StreamPosition loadAcquisitionState(const std::string& path, const Scene& scene, Acquisition& acquisition);

// The stage's side: --checkpoint and --restart (common/checkpoint_file.h options).
class AcquisitionCheckpoints {
 public:
  AcquisitionCheckpoints(const StageEnv& env, const Scene& scene);
  // Topics to subscribe to besides mr: checkpoint, if states are saved.
  bool wantsCheckpointMessages() const noexcept { return !savePath_.empty(); }
  // The stream position to continue at (restart), read before the stream is opened.
  std::optional<StreamPosition> resumeAt() const noexcept { return resumeAt_; }
  // Loads the restart state into the acquisition (no-op without --restart).
  void restore(Acquisition& acquisition) const;
  // On a checkpoint message: saves the state (if --checkpoint) and logs the checkpoint line.
  void save(const Acquisition& acquisition, const Snapshot& checkpointMessage) const;

 private:
  const StageEnv& env_;
  const Scene& scene_;
  std::string savePath_, restartPath_;
  std::optional<StreamPosition> resumeAt_;
};

}  // namespace fbmr::mr
