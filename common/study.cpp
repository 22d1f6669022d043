#include "common/study.h"

#include "common/errors.h"
#include "common/format.h"
#include "common/h5.h"
#include "common/scene.h"

namespace fbmr {

StudyMember StudyMember::fromScene(const Scene& scene) {
  StudyMember m;
  m.members = static_cast<int>(scene.getInt("study.members"));
  m.member = static_cast<int>(scene.getInt("study.member"));
  if (m.member >= m.members)
    throw InputError(scene.where("study.member") + " = " + std::to_string(m.member) +
                     ": must be below study.members = " + std::to_string(m.members) + " (members are 0 to " +
                     std::to_string(m.members - 1) + ")");
  return m;
}

ScheduleShare shareOf(std::uint64_t total, const StudyMember& m) {
  const auto members = static_cast<std::uint64_t>(m.members), k = static_cast<std::uint64_t>(m.member);
  // total * k stays far below 2^64 for any schedule the scene allows (averages * nz < 2^31, M < 2^20).
  const std::uint64_t first = total * k / members, end = total * (k + 1) / members;
  return {first, end - first};
}

bool StudyRecord::allHeld() const { return static_cast<int>(held.size()) == members; }

namespace {
std::string listed(const std::vector<int>& members) {
  std::vector<std::string> items;
  for (int k : members) items.push_back(std::to_string(k));
  return joined(items, ", ");
}
}  // namespace

std::string StudyRecord::describeHeld() const { return listed(held); }

void writeStudyRecord(hid_t root, const StudyRecord& r) {
  h5::Handle g = h5::createGroup(root, "study");
  h5::writeAttribute(g.get(), "members", static_cast<std::int64_t>(r.members));
  h5::writeAttribute(g.get(), "all_members_held", static_cast<std::int64_t>(r.allHeld()));
  if (r.mergedFrom.empty() && r.held.size() == 1)
    h5::writeAttribute(g.get(), "member", static_cast<std::int64_t>(r.held.front()));
  if (!r.mergedFrom.empty()) h5::writeAttribute(g.get(), "merged_from", joined(r.mergedFrom, "\n"));
  std::vector<std::int64_t> held(r.held.begin(), r.held.end());
  h5::writeInts(g.get(), "members_held", {static_cast<hsize_t>(held.size())}, held.data(), "1");
  h5::makeDimensionScale(g.get(), "members_held");
}

StudyRecord readStudyRecord(hid_t root, const std::string& path) {
  StudyRecord r;
  if (!h5::exists(root, "study")) {
    r.held = {0};
    return r;
  }
  h5::Handle g = h5::openGroup(root, "study", path);
  r.members = static_cast<int>(h5::readIntAttribute(g.get(), "members", path + ": /study"));
  for (auto k : h5::readInts(g.get(), "members_held", path)) {
    if (k < 0 || k >= r.members)
      throw IoError(path + ": /study/members_held holds member " + std::to_string(k) + " of a study of " +
                    std::to_string(r.members));
    r.held.push_back(static_cast<int>(k));
  }
  if (r.members < 1 || r.held.empty()) throw IoError(path + ": /study holds no member");
  return r;
}

void MemberSet::add(const StudyRecord& r, const std::string& path) {
  if (paths_.empty()) {
    members_ = r.members;
    heldBy_.assign(static_cast<std::size_t>(members_), -1);
  } else if (r.members != members_) {
    throw InputError(path + ": is from a study of " + std::to_string(r.members) + " members (study.members), " +
                     paths_.front() + " from one of " + std::to_string(members_));
  }
  for (int k : r.held) {
    const int other = heldBy_[static_cast<std::size_t>(k)];
    if (other >= 0)
      throw InputError(path + ": holds member " + std::to_string(k) + ", which " +
                       paths_[static_cast<std::size_t>(other)] + " holds too (each member may be merged once)");
    heldBy_[static_cast<std::size_t>(k)] = static_cast<int>(paths_.size());
  }
  paths_.push_back(path);
}

StudyRecord MemberSet::record() const {
  StudyRecord r;
  r.members = members_;
  for (int k = 0; k < members_; ++k)
    if (heldBy_[static_cast<std::size_t>(k)] >= 0) r.held.push_back(k);
  r.mergedFrom = paths_;
  return r;
}

std::vector<int> MemberSet::missing() const {
  std::vector<int> out;
  for (int k = 0; k < members_; ++k)
    if (heldBy_[static_cast<std::size_t>(k)] < 0) out.push_back(k);
  return out;
}

std::string MemberSet::describeMissing() const {
  const auto m = missing();
  return (m.size() == 1 ? "member " : "members ") + listed(m) + " of " + std::to_string(members_);
}

}  // namespace fbmr
