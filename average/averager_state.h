// average's checkpoints (docs/stream.md, "Checkpoints"): at every checkpoint message the
// averager's sums, weights and frame counts are saved atomically with the stream position; a
// restarted average loads them and expects the stream to continue there.
//
// State file: root attrs format = "fluidbed-mr average state", format_version = 1, complete;
//   /scene, /provenance, /stream (common/checkpoint_file.h);
//   /averager: attrs frames, methods (comma-separated); f1_sum, f2_sum, occupied (pixels);
//     per particle block b (rows): tophat_wv, tophat_w, gauss_wv, gauss_w, vol_wv, vol_w
//     (blocks, pixels) and outside (blocks).
#pragma once

#include <optional>
#include <string>

#include "average/averaging_methods.h"
#include "common/h5.h"
#include "common/message.h"
#include "common/scene.h"
#include "common/stage.h"

namespace fbmr {

inline constexpr h5::FileFormat c_averagerStateFormat{"fluidbed-mr average state", 1, "average state"};

void saveAveragerState(const std::string& path, const Averager& averager, const Scene& scene,
                       const Provenance& provenance, const StreamPosition& position);
// Loads a state into a fresh averager of the same scene and methods; returns its stream position.
// IoError naming the file if it belongs to another scene, other methods or another grid.
StreamPosition loadAveragerState(const std::string& path, const Scene& scene, Averager& averager);

// The stage's side: --checkpoint and --restart (common/checkpoint_file.h options).
class AveragerCheckpoints {
 public:
  AveragerCheckpoints(const StageEnv& env, const Scene& scene);
  bool wantsCheckpointMessages() const noexcept { return !savePath_.empty(); }
  std::optional<StreamPosition> resumeAt() const noexcept { return resumeAt_; }
  void restore(Averager& averager) const;
  // On a checkpoint message: saves the state (if --checkpoint) and logs the checkpoint line.
  void save(const Averager& averager, const Snapshot& checkpointMessage) const;

 private:
  const StageEnv& env_;
  const Scene& scene_;
  std::string savePath_, restartPath_;
  std::optional<StreamPosition> resumeAt_;
};

}  // namespace fbmr
