// Members of a study: one acquisition split into M independent members, each a pipeline of its
// own (its own bed), merged afterwards into one result (mrsim --merge, average --merge).
//
// The schedule: the global sequence of averages * nz excitations (mrsim/phase_order.h) is the
// same for every member; member k of M takes the contiguous block
//   [floor(k N / M), floor((k + 1) N / M))   of the N excitations,
// so the blocks partition the schedule and their sizes differ by at most one. Contiguous rather
// than every M-th excitation because then, when M divides mr.averages, each member acquires whole
// averages (whole permutations under random_permutation): every member's own k-space visits every
// line equally often and reconstructs to a map of its own, which is what a noise floor between
// members needs; every M-th excitation would leave each member's lines visited unevenly at random.
// Windows carry their global excitation index in the stream, so a member reads its block from a
// stream of the whole schedule too.
//
// Output files carry /study (writeStudyRecord; docs/formats.md): which member wrote them, or
// which members a merge holds.
#pragma once

#include <hdf5.h>

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace fbmr {

class Scene;

// study.members and study.member of a scene.
struct StudyMember {
  int members = 1;
  int member = 0;
  // InputError naming study.member and its bound when member >= members.
  static StudyMember fromScene(const Scene& scene);
};

// A contiguous block [first, first + count) of a global sequence.
struct ScheduleShare {
  std::uint64_t first = 0;
  std::uint64_t count = 0;
  std::uint64_t end() const noexcept { return first + count; }
  bool contains(std::uint64_t index) const noexcept { return index >= first && index < end(); }
};

// The block member m takes of a global sequence of `total` items (file comment).
ScheduleShare shareOf(std::uint64_t total, const StudyMember& m);

// What an output file holds: the study's member count, the members in it (one for a member's own
// output, several for a merge), and for a merge the files it came from.
struct StudyRecord {
  int members = 1;
  std::vector<int> held;
  std::vector<std::string> mergedFrom;
  bool allHeld() const;
  std::string describeHeld() const;  // "0, 2"
  static StudyRecord ofMember(const StudyMember& m) { return {m.members, {m.member}, {}}; }
};

// /study: attributes members, all_members_held (0/1), member (a member's own output only),
// merged_from (a merge only: the input files, one per line); dataset members_held (int64).
void writeStudyRecord(hid_t root, const StudyRecord& record);
// Reads /study; a file without it (written before studies existed) is member 0 of 1.
StudyRecord readStudyRecord(hid_t root, const std::string& path);

// The members gathered for a merge: refuses, with one InputError naming the file, a file from a
// study of another member count or one holding a member already gathered.
class MemberSet {
 public:
  void add(const StudyRecord& record, const std::string& path);
  StudyRecord record() const;  // held in ascending order, mergedFrom in the order added
  std::vector<int> missing() const;
  std::string describeMissing() const;  // "members 1, 2 of 3"

 private:
  int members_ = 0;
  std::vector<int> heldBy_;  // per member index: which input (index into paths_), -1 if none
  std::vector<std::string> paths_;
};

// A merge's result: the members' sums added in member order (so it does not depend on the order
// of the files), the record of the lowest member, and what is missing.
template <class Stored>
struct MergedMembers {
  Stored sum;                // the lowest member's record with every member's sums added; sum.study lists the members
  std::string scenePath;     // the file whose scene sum.sceneToml is
  std::vector<int> missing;  // members of the study absent from the inputs
  std::string missingText;   // "member 2 of 3"
};

// Gathers the members of `paths` for a merge: read(path) -> a Member with .path and .stored (whose
// .study is its StudyRecord); same(first, other) throws if other cannot merge with first;
// add(sum, stored) adds one member's sums. Refuses, through MemberSet, a member count that differs
// and a member given twice.
template <class Member, class Read, class Same, class Add>
auto mergeMembers(const std::vector<std::string>& paths, Read read, Same same, Add add)
    -> MergedMembers<decltype(Member::stored)> {
  if (paths.empty()) throw std::invalid_argument("mergeMembers: no member files");
  std::vector<Member> members;
  MemberSet set;
  for (const auto& path : paths) {
    members.push_back(read(path));
    if (members.size() > 1) same(members.front(), members.back());
    set.add(members.back().stored.study, path);
  }
  std::sort(members.begin(), members.end(),
            [](const Member& a, const Member& b) { return a.stored.study.held.front() < b.stored.study.held.front(); });
  MergedMembers<decltype(Member::stored)> merged;
  merged.sum = members.front().stored;
  merged.scenePath = members.front().path;
  for (std::size_t i = 1; i < members.size(); ++i) add(merged.sum, members[i].stored);
  merged.sum.study = set.record();
  merged.missing = set.missing();
  if (!merged.missing.empty()) merged.missingText = set.describeMissing();
  return merged;
}

}  // namespace fbmr
