// mrsim's output file (docs/formats.md):
//   /maps/mr_type/velocity_z, weight (= |I_0|)  the velocity map on the shared grid (map_file.h)
//   /mr                                        attributes: every sequence parameter and count,
//                                              scheduled_excitations (the study's averages * nz)
//   /mr/kspace_re, kspace_im    (3, nz, nx)    raw accumulators, flow index 0,1,2 = -G, 0, +G
//   /mr/line_visits             (nz)           excitations per k-space line
//   /mr/flow_gradient_t_m       (3)
//   /mr/magnitude, phase_plus, phase_minus, aliased_fraction, signal_weight, aliased_weight (nz, nx)
//   /study                                     the member, or the members merged (common/study.h)
//   /scene, /provenance
// readAcquisition() reads back what --reconstruct needs, checking shapes against the scene.
#pragma once

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "common/h5.h"
#include "common/provenance.h"
#include "common/scene.h"
#include "common/study.h"
#include "mrsim/kspace.h"
#include "mrsim/reconstruct.h"
#include "mrsim/sequence.h"

namespace fbmr::mr {

inline constexpr const char* c_mrMethod = "mr_type";

// One /mr attribute: a sequence parameter as stored. acquired: fixed by the acquisition (members
// of one study must agree on it); false for the reconstruction's own (--reconstruct may change it).
struct SequenceAttribute {
  std::string name;
  std::variant<double, std::int64_t, std::string> value;
  bool acquired = true;
};
std::vector<SequenceAttribute> sequenceAttributes(const SequenceParams& params);

// Writes into `file`, opened (its PATH.partial created) before the work, and commits it.
void writeResult(h5::OutputFile& file, const Scene& scene, const Provenance& provenance, const SequenceParams& params,
                 const StudyRecord& study, const KSpace& kspace, const AcquisitionStats& stats,
                 const Reconstruction& result);

struct StoredAcquisition {
  std::string sceneToml;
  StudyRecord study;
  KSpace kspace;
  AcquisitionStats stats;
};

// Reads a file written by writeResult (IoError naming the file and what is missing or wrong).
StoredAcquisition readAcquisition(const std::string& path);
// Checks a stored acquisition against the parameters it will be reconstructed with.
void checkAcquisition(const StoredAcquisition& stored, const SequenceParams& params, const std::string& path);

}  // namespace fbmr::mr
