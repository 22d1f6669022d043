// Unit tests of common/checksum.cpp and common/provenance.cpp: SHA-256 against the FIPS 180-4
// examples, the inputs a provenance lists, and what /provenance holds.
#include "common/provenance.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "common/checksum.h"
#include "common/errors.h"
#include "common/h5.h"
#include "common/scene.h"
#include "tests/common/temp_dir.h"
#include "tests/support/expect_message.h"

namespace fbmr {
namespace {

TEST(Checksum, Sha256MatchesTheStandardsExamples) {
  EXPECT_EQ(sha256OfBytes(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256OfBytes("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256OfBytes("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(Checksum, AFileHashesLikeItsBytesAcrossReadBlocks) {
  testing::TempDir dir;
  const std::string bytes(3 * (1 << 20) + 17, 'a');  // more than one 1 MiB read
  std::ofstream(dir.file("a.bin"), std::ios::binary) << bytes;
  EXPECT_EQ(sha256OfFile(dir.file("a.bin")), sha256OfBytes(bytes));
  testing::expectContains(testing::messageOf<IoError>([&] { (void)sha256OfFile(dir.file("none.bin")); }),
                          {"none.bin", "cannot open"});
}

TEST(Provenance, ListsEachInputOnceWithItsChecksum) {
  testing::TempDir dir;
  std::ofstream(dir.file("scene.toml")) << "abc";
  const char* argv[] = {"simulate", "--scene", "scene.toml"};
  Provenance p = Provenance::current("simulate", 3, argv);
  p.addInput("--scene", dir.file("scene.toml"));
  p.addInput("--scene", dir.file("scene.toml"));
  p.addInput("--preset", dir.file("scene.toml"));
  EXPECT_EQ(p.describeInputs(), "--scene\t" + dir.file("scene.toml") + "\t" + sha256OfBytes("abc") + "\n--preset\t" +
                                    dir.file("scene.toml") + "\t" + sha256OfBytes("abc"));
  EXPECT_EQ(versionLine("simulate"), "simulate " + p.version + " (git " + p.gitCommit + ")");
  EXPECT_TRUE(p.gitCommit == "unknown" || p.gitCommit.size() == 12) << p.gitCommit;

  const Scene scene = Scene::fromString("[run]\nduration_s = 1.0\n", "scene.toml");
  {
    h5::OutputFile out(dir.file("out.h5"));
    writeSceneAndProvenance(out.root(), scene, p);
    out.commit();
  }
  h5::Handle f = h5::openForReading(dir.file("out.h5"));
  h5::Handle g = h5::openGroup(f.get(), "provenance", "out.h5");
  EXPECT_EQ(h5::readStringAttribute(g.get(), "git_commit", "out.h5"), p.gitCommit);
  EXPECT_EQ(h5::readStringAttribute(g.get(), "input_files", "out.h5"), p.describeInputs());
}

}  // namespace
}  // namespace fbmr
