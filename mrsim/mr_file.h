// mrsim's output file (docs/formats.md):
//   /maps/mr_type/velocity_z, weight (= |I_0|)  the velocity map on the shared grid (map_file.h)
//   /mr                                        attributes: every sequence parameter and count
//   /mr/kspace_re, kspace_im    (3, nz, nx)    raw accumulators, flow index 0,1,2 = -G, 0, +G
//   /mr/line_visits             (nz)           excitations per k-space line
//   /mr/flow_gradient_t_m       (3)
//   /mr/magnitude, phase_plus, phase_minus, aliased_fraction, signal_weight, aliased_weight (nz, nx)
//   /scene, /provenance
// readAcquisition() reads back what --reconstruct needs, checking shapes against the scene.
#pragma once

#include <string>

#include "common/provenance.h"
#include "common/scene.h"
#include "mrsim/kspace.h"
#include "mrsim/reconstruct.h"
#include "mrsim/sequence.h"

namespace fbmr::mr {

inline constexpr const char* c_mrMethod = "mr_type";

void writeResult(const std::string& path, const Scene& scene, const Provenance& provenance,
                 const SequenceParams& params, const KSpace& kspace, const AcquisitionStats& stats,
                 const Reconstruction& result);

struct StoredAcquisition {
  std::string sceneToml;
  KSpace kspace;
  AcquisitionStats stats;
};

// Reads a file written by writeResult (IoError naming the file and what is missing or wrong).
StoredAcquisition readAcquisition(const std::string& path);
// Checks a stored acquisition against the parameters it will be reconstructed with.
void checkAcquisition(const StoredAcquisition& stored, const SequenceParams& params, const std::string& path);

}  // namespace fbmr::mr
