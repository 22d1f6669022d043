// A model outside the DEM whose state a checkpoint carries (the gas coupling in /checkpoint/coupling,
// the run loop's output sums in /checkpoint/output). It writes and reads its own named datasets,
// with units, in its group (docs/formats.md, "State files and checkpoints"); state_file.h creates
// and opens the group.
#pragma once

#include <string>

#include <hdf5.h>

namespace fbmr::dem {

inline constexpr const char* c_checkpointPartGroup = "coupling";
// The group of the run loop's sums between outputs (simulate/run_dem_loop.h).
inline constexpr const char* c_outputPartGroup = "output";

class CheckpointPart {
 public:
  virtual ~CheckpointPart() = default;
  // Writes this model's state into `group` (empty when called).
  virtual void saveCheckpoint(hid_t group) const = 0;
  // Reads it back from `group` of `file`: IoError naming the file and dataset if one is missing
  // or does not match this model (grid, particle count).
  virtual void restoreCheckpoint(hid_t group, const std::string& file) = 0;
};

}  // namespace fbmr::dem
