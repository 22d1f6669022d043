#include "mrsim/merge.h"

#include <algorithm>
#include <charconv>

#include "common/errors.h"
#include "common/scene.h"

namespace fbmr::mr {

namespace {

struct Member {
  std::string path;
  StoredAcquisition stored;
  SequenceParams params;
};

// The shortest text that reads back as the same value.
std::string describe(const std::variant<double, std::int64_t, std::string>& v) {
  if (const auto* text = std::get_if<std::string>(&v)) return *text;
  char buf[32];
  const auto r = std::holds_alternative<double>(v) ? std::to_chars(buf, buf + sizeof buf, std::get<double>(v))
                                                   : std::to_chars(buf, buf + sizeof buf, std::get<std::int64_t>(v));
  return std::string(buf, r.ptr);
}

// InputError naming b's file if it was acquired with another grid, sequence or schedule than a.
void checkSameAcquisition(const Member& a, const Member& b) {
  if (!(a.params.grid == b.params.grid))
    throw InputError(b.path + ": its map grid is " + b.params.grid.describe() + ", " + a.path + "'s is " +
                     a.params.grid.describe() + " (members of one study share one grid)");
  const auto attrsA = sequenceAttributes(a.params), attrsB = sequenceAttributes(b.params);
  for (std::size_t i = 0; i < attrsA.size(); ++i) {
    if (!attrsA[i].acquired || attrsA[i].value == attrsB[i].value) continue;
    throw InputError(b.path + ": /mr " + attrsB[i].name + " = " + describe(attrsB[i].value) + ", " + a.path + " has " +
                     describe(attrsA[i].value) + " (members of one study share one sequence and schedule)");
  }
}

Member readMember(const std::string& path) {
  Member m{path, readAcquisition(path), {}};
  m.params = SequenceParams::fromScene(Scene::fromString(m.stored.sceneToml, path + ":/scene"));
  checkAcquisition(m.stored, m.params, path);
  if (m.stored.study.members != m.params.study.members)
    throw IoError(path + ": /study says " + std::to_string(m.stored.study.members) + " members, its scene's " +
                  "study.members " + std::to_string(m.params.study.members));
  return m;
}

void add(std::vector<double>& total, const std::vector<double>& part) {
  for (std::size_t i = 0; i < total.size(); ++i) total[i] += part[i];
}

void add(StoredAcquisition& total, const StoredAcquisition& part) {
  add(total.kspace.re, part.kspace.re);
  add(total.kspace.im, part.kspace.im);
  for (std::size_t l = 0; l < total.kspace.visits.size(); ++l) total.kspace.visits[l] += part.kspace.visits[l];
  AcquisitionStats& s = total.stats;
  const AcquisitionStats& p = part.stats;
  s.excitations += p.excitations;
  s.particleExcitations += p.particleExcitations;
  s.contributing += p.contributing;
  s.droppedJump += p.droppedJump;
  s.droppedCoilCrossing += p.droppedCoilCrossing;
  s.outsideCoil += p.outsideCoil;
  s.particleIntervals += p.particleIntervals;
  add(s.signalWeight, p.signalWeight);
  add(s.aliasedWeight, p.aliasedWeight);
}

}  // namespace

MergedAcquisition mergeAcquisitions(const std::vector<std::string>& paths) {
  if (paths.empty()) throw InputError("--merge: no member files given");
  return mergeMembers<Member>(paths, readMember, checkSameAcquisition,
                              [](StoredAcquisition& sum, const StoredAcquisition& part) { add(sum, part); });
}

}  // namespace fbmr::mr
