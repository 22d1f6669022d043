// Unit tests of common/study.cpp: the members' blocks of a schedule, the member keys' check, the
// member bookkeeping of a merge and the /study record's round trip.
#include "common/study.h"

#include <gtest/gtest.h>

#include "common/errors.h"
#include "common/h5.h"
#include "common/scene.h"
#include "tests/common/temp_dir.h"

namespace fbmr {
namespace {

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Study, MembersBlocksPartitionTheScheduleInOrder) {
  for (std::uint64_t total : {1u, 7u, 64u, 128u, 2048u})
    for (int members : {1, 2, 3, 4, 7}) {
      std::uint64_t next = 0, smallest = total, largest = 0;
      for (int k = 0; k < members; ++k) {
        const ScheduleShare s = shareOf(total, {members, k});
        EXPECT_EQ(s.first, next) << total << " items, member " << k << " of " << members;
        next = s.end();
        smallest = std::min(smallest, s.count);
        largest = std::max(largest, s.count);
      }
      EXPECT_EQ(next, total) << "the blocks cover the schedule";
      EXPECT_LE(largest - smallest, 1u) << total << " items in " << members << " blocks";
    }
  // 2048 excitations of 32 averages of 64 lines in 4 members: 8 whole averages each.
  EXPECT_EQ(shareOf(2048, {4, 3}).first, 1536u);
  EXPECT_EQ(shareOf(2048, {4, 3}).count, 512u);
}

TEST(Study, MemberKeysDefaultToOneMemberAndAreChecked) {
  const StudyMember one = StudyMember::fromScene(Scene::fromString("", "s.toml"));
  EXPECT_EQ(one.members, 1);
  EXPECT_EQ(one.member, 0);
  const StudyMember m = StudyMember::fromScene(Scene::fromString("[study]\nmembers = 3\nmember = 2\n", "s.toml"));
  EXPECT_EQ(m.members, 3);
  EXPECT_EQ(m.member, 2);
  const std::string e =
      errorOf([] { StudyMember::fromScene(Scene::fromString("[study]\nmembers = 3\nmember = 3\n", "s.toml")); });
  EXPECT_NE(e.find("s.toml: study.member = 3"), std::string::npos) << e;
  EXPECT_NE(e.find("below study.members = 3"), std::string::npos) << e;
  EXPECT_THROW(Scene::fromString("[study]\nmembers = 0\n", "s.toml"), InputError);
}

TEST(Study, MemberSetRefusesDuplicatesAndOtherStudies) {
  MemberSet set;
  set.add({3, {2}, {}}, "c.h5");
  set.add({3, {0}, {}}, "a.h5");
  std::string e = errorOf([&] { set.add({3, {2}, {}}, "d.h5"); });
  EXPECT_NE(e.find("d.h5: holds member 2, which c.h5 holds too"), std::string::npos) << e;
  e = errorOf([&] { set.add({2, {1}, {}}, "e.h5"); });
  EXPECT_NE(e.find("e.h5: is from a study of 2 members"), std::string::npos) << e;
  EXPECT_EQ(set.missing(), std::vector<int>{1});
  EXPECT_EQ(set.describeMissing(), "member 1 of 3");
  const StudyRecord r = set.record();
  EXPECT_EQ(r.held, (std::vector<int>{0, 2}));
  EXPECT_EQ(r.mergedFrom, (std::vector<std::string>{"c.h5", "a.h5"}));
  EXPECT_FALSE(r.allHeld());
}

TEST(Study, RecordRoundTripsAndOldFilesAreOneMember) {
  testing::TempDir dir;
  const std::string path = dir.file("s.h5");
  {
    h5::OutputFile f(path);
    writeStudyRecord(f.root(), {3, {0, 1, 2}, {"a.h5", "b.h5"}});
    f.commit();
  }
  h5::Handle file = h5::openForReading(path);
  const StudyRecord r = readStudyRecord(file.get(), path);
  EXPECT_EQ(r.members, 3);
  EXPECT_EQ(r.held, (std::vector<int>{0, 1, 2}));
  EXPECT_TRUE(r.allHeld());
  EXPECT_EQ(h5::readStringAttribute(h5::openGroup(file.get(), "study", path).get(), "merged_from", path), "a.h5\nb.h5");
  const std::string old = dir.file("old.h5");
  {
    h5::OutputFile f(old);
    f.commit();
  }
  h5::Handle oldFile = h5::openForReading(old);
  const StudyRecord o = readStudyRecord(oldFile.get(), old);
  EXPECT_EQ(o.members, 1);
  EXPECT_EQ(o.held, std::vector<int>{0});
}

}  // namespace
}  // namespace fbmr
