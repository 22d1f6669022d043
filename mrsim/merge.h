// mrsim --merge: the members of one study (common/study.h) summed into one acquisition. The
// k-space accumulators, line visits and counts are sums over excitations, so the members' sums
// added give the single run's sums (in another order: equal to round-off); the reconstruction then
// runs on them as on any acquisition. Refused, with one InputError naming the file: a member of
// another sequence, grid or schedule (phase order, seed, averages, study.members), or one holding
// a member already merged.
#pragma once

#include <string>
#include <vector>

#include "common/study.h"
#include "mrsim/mr_file.h"

namespace fbmr::mr {

using MergedAcquisition = MergedMembers<StoredAcquisition>;  // common/study.h

// Reads and sums the members' files, in member order (so the result does not depend on the
// order of paths).
MergedAcquisition mergeAcquisitions(const std::vector<std::string>& paths);

}  // namespace fbmr::mr
