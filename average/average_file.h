// average's output file (docs/formats.md, map files): the maps of the methods averaged, each with
// its weighted sum and weight (averaging_methods.h, MethodSums), so that files merge exactly:
//   /maps                           grid attributes, frames, particle_frames_outside_grid
//   /maps/<method>/velocity_z, weight, weighted_sum    (nz, nx)
//   /study                          the member, or the members merged (common/study.h)
//   /scene, /provenance
#pragma once

#include <string>

#include "average/averaging_methods.h"
#include "common/h5.h"
#include "common/provenance.h"
#include "common/scene.h"
#include "common/study.h"

namespace fbmr {

// Writes the maps of `sums` and everything above into an open output file (not committed).
void writeAverages(h5::OutputFile& out, const Scene& scene, const Provenance& provenance, const MapGrid& grid,
                   const SliceConfig& slice, const AverageSums& sums, const StudyRecord& study);

struct StoredAverages {
  std::string sceneToml;
  MapGrid grid;
  SliceConfig slice;  // from the stored scene
  StudyRecord study;
  AverageSums sums;  // methods in registry order
};

// Reads a file written by writeAverages: IoError naming the file and what is missing or wrong
// (a map that is not one of average's methods, one without its weighted sum).
StoredAverages readAverages(const std::string& path);

}  // namespace fbmr
