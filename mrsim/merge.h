// mrsim --merge: the members of one study (common/study.h) summed into one acquisition. The
// k-space accumulators, line visits and counts are sums over excitations, so the members' sums
// added give the single run's sums (in another order: equal to round-off); the reconstruction then
// runs on them as on any acquisition. Refused, with one InputError naming the file: a member of
// another sequence, grid or schedule (phase order, seed, averages, study.members), or one holding
// a member already merged.
#pragma once

#include <string>
#include <vector>

#include "mrsim/mr_file.h"

namespace fbmr::mr {

struct MergedAcquisition {
  StoredAcquisition acquisition;  // sums; sceneToml is the lowest member's; study lists the members
  std::string scenePath;          // the file whose scene sceneToml is
  std::vector<int> missing;       // members of the study absent from the inputs
  std::string missingText;        // "member 2 of 3"
};

// Reads and sums the members' files, in member order (so the result does not depend on the
// order of paths).
MergedAcquisition mergeAcquisitions(const std::vector<std::string>& paths);

}  // namespace fbmr::mr
