// Unit tests of common/checkpoint_file.cpp: which checkpoint is kept as NAME.previous.h5, and
// which file --restart-checkpoint N takes, when simulate's end-of-run checkpoint (not announced by
// a message, at a later stream position) follows the last checkpoint message.
#include "common/checkpoint_file.h"

#include <gtest/gtest.h>

#include "common/errors.h"
#include "tests/common/temp_dir.h"

namespace fbmr {
namespace {

constexpr h5::FileFormat c_format{"fluidbed-mr checkpoint test", 1, "test checkpoint"};

// A checkpoint at `frames` frames after `checkpoints` checkpoint messages, saved at `point`;
// the format writes no end_of_run with `legacy` (a file from before the mark existed).
void save(const std::string& path, std::uint64_t frames, std::uint64_t checkpoints, CheckpointPoint point,
          bool legacy = false) {
  h5::OutputFile out(path);
  h5::writeFormat(out.root(), c_format);
  writeStreamPosition(out.root(), StreamPosition{frames, 0, 0, checkpoints}, point);
  if (legacy) {
    h5::Handle g = h5::openGroup(out.root(), "stream", path);
    ASSERT_GE(H5Adelete(g.get(), "end_of_run"), 0);
  }
  commitCheckpoint(out);
}

struct Saved {
  std::uint64_t frames;
  std::uint64_t checkpoints;
  bool endOfRun;
  bool operator==(const Saved&) const = default;
};

Saved read(const std::string& path) {
  h5::Handle f = h5::openFormatted(path, c_format);
  const auto p = readStreamPosition(f.get(), path);
  return {p->frames, p->checkpoints, isEndOfRunCheckpoint(f.get(), path)};
}

TEST(CheckpointFile, EachMessageCheckpointKeepsTheOneBeforeAsPrevious) {
  testing::TempDir dir;
  const std::string path = dir.file("c.h5");
  save(path, 4, 1, CheckpointPoint::message);
  save(path, 8, 2, CheckpointPoint::message);
  EXPECT_EQ(read(path), (Saved{8, 2, false}));
  EXPECT_EQ(read(previousCheckpointPath(path)), (Saved{4, 1, false}));
  EXPECT_EQ(chooseRestartFile(path, 1, c_format), previousCheckpointPath(path));
  EXPECT_EQ(chooseRestartFile(path, 2, c_format), path);
}

// The run ends after message 2 (its end-of-run checkpoint keeps message 2's as previous); run
// again from message 2, it ends again: message 2's checkpoint is still the previous one, and
// --restart-checkpoint 2 takes it, not the end-of-run file that also counts 2 messages.
TEST(CheckpointFile, AnEndOfRunCheckpointIsNeverKeptAsPrevious) {
  testing::TempDir dir;
  const std::string path = dir.file("c.h5");
  save(path, 4, 1, CheckpointPoint::message);
  save(path, 8, 2, CheckpointPoint::message);
  for (int run = 0; run < 2; ++run) {
    save(path, 12, 2, CheckpointPoint::endOfRun);
    EXPECT_EQ(read(path), (Saved{12, 2, true}));
    EXPECT_EQ(read(previousCheckpointPath(path)), (Saved{8, 2, false}));
    EXPECT_EQ(chooseRestartFile(path, 2, c_format), previousCheckpointPath(path));
  }
  EXPECT_EQ(chooseRestartFile(path, std::nullopt, c_format), path);  // no number: the file named
  // A later message's checkpoint (a run extended from the end) replaces the end-of-run file.
  save(path, 16, 3, CheckpointPoint::message);
  EXPECT_EQ(read(previousCheckpointPath(path)), (Saved{8, 2, false}));
}

TEST(CheckpointFile, NeitherFileAtTheMessageNamesWhatEachHolds) {
  testing::TempDir dir;
  const std::string path = dir.file("c.h5");
  save(path, 8, 2, CheckpointPoint::message);
  save(path, 12, 2, CheckpointPoint::endOfRun);
  try {
    chooseRestartFile(path, 1, c_format);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "--restart-checkpoint 1: " + path +
                                         " holds the end of a run after checkpoint 2, and " +
                                         previousCheckpointPath(path) + " holds checkpoint 2");
  }
}

TEST(CheckpointFile, AFileWithoutTheMarkIsAMessagesCheckpoint) {
  testing::TempDir dir;
  const std::string path = dir.file("c.h5");
  save(path, 8, 2, CheckpointPoint::message, /*legacy=*/true);
  EXPECT_EQ(read(path), (Saved{8, 2, false}));
  save(path, 12, 2, CheckpointPoint::endOfRun);
  EXPECT_EQ(read(previousCheckpointPath(path)), (Saved{8, 2, false}));
  EXPECT_EQ(chooseRestartFile(path, 2, c_format), previousCheckpointPath(path));
}

TEST(CheckpointFile, AMarkThatIsNotAnIntegerIsRefusedNamingTheFile) {
  testing::TempDir dir;
  const std::string path = dir.file("c.h5");
  {
    h5::OutputFile out(path);
    h5::writeFormat(out.root(), c_format);
    writeStreamPosition(out.root(), StreamPosition{8, 0, 0, 2});
    h5::Handle g = h5::openGroup(out.root(), "stream", path);
    ASSERT_GE(H5Adelete(g.get(), "end_of_run"), 0);
    h5::writeAttribute(g.get(), "end_of_run", std::string("yes"));
    out.commit();
  }
  try {
    chooseRestartFile(path, 2, c_format);
    FAIL() << "expected an error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": /stream"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("end_of_run"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fbmr
