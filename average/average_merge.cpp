#include "average/average_merge.h"

#include <algorithm>

#include "common/errors.h"
#include "common/format.h"

namespace fbmr {

namespace {

struct Member {
  std::string path;
  StoredAverages stored;
};

std::string methodList(const AverageSums& sums) {
  std::vector<std::string> names;
  for (const auto& m : sums.methods) names.push_back(methodName(m.method));
  return joined(names, ",");
}

// InputError naming b's file if its maps cannot be summed with a's.
void checkSameAverages(const Member& a, const Member& b) {
  const auto mismatch = [&](const std::string& what, const std::string& valueB, const std::string& valueA) {
    throw InputError(b.path + ": " + what + " " + valueB + ", " + a.path + " has " + valueA +
                     " (members of one study are averaged alike)");
  };
  if (!(a.stored.grid == b.stored.grid)) mismatch("map grid", b.stored.grid.describe(), a.stored.grid.describe());
  if (methodList(a.stored.sums) != methodList(b.stored.sums))
    mismatch("methods", methodList(b.stored.sums), methodList(a.stored.sums));
  const SliceConfig &sa = a.stored.slice, &sb = b.stored.slice;
  if (sa.tophatHalfwidth_m != sb.tophatHalfwidth_m)
    mismatch("slice.tophat_halfwidth_m =", formatNumber(sb.tophatHalfwidth_m), formatNumber(sa.tophatHalfwidth_m));
  if (sa.gaussianSigma_m != sb.gaussianSigma_m)
    mismatch("slice.gaussian_sigma_m =", formatNumber(sb.gaussianSigma_m), formatNumber(sa.gaussianSigma_m));
  if (sa.centreY_m != sb.centreY_m)
    mismatch("slice.centre_y_m =", formatNumber(sb.centreY_m), formatNumber(sa.centreY_m));
}

}  // namespace

MergedAverages mergeAverages(const std::vector<std::string>& paths) {
  if (paths.empty()) throw InputError("--merge: no member files given");
  return mergeMembers<Member>(
      paths,
      [](const std::string& path) {
        return Member{path, readAverages(path)};
      },
      checkSameAverages, [](StoredAverages& sum, const StoredAverages& part) { addSums(sum.sums, part.sums); });
}

}  // namespace fbmr
