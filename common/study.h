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

#include <cstdint>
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

}  // namespace fbmr
