// average --merge: the members of one study (common/study.h) summed into one set of maps. Each
// method's weighted sums and weights are sums over frames (averaging_methods.h, MethodSums), so the
// members' sums added are the sums over all their frames: the maps of a single run over those
// frames to round-off, never an average of the members' maps. Refused, with one InputError naming
// the file: another grid, other methods, other slice parameters, another study.members, or a
// member already merged.
#pragma once

#include <string>
#include <vector>

#include "average/average_file.h"
#include "common/study.h"

namespace fbmr {

using MergedAverages = MergedMembers<StoredAverages>;  // common/study.h

// Reads and sums the members' files in member order (the result does not depend on the order of
// paths).
MergedAverages mergeAverages(const std::vector<std::string>& paths);

}  // namespace fbmr
