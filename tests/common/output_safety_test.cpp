// Writing safely: an output that is an input is refused before any work (common/output_paths.h),
// and an HDF5 output that cannot be written in full (the file size limit standing in for a full
// disk) fails with one error and leaves neither the file nor its .partial (common/h5.h).
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <vector>

#include "common/errors.h"
#include "common/h5.h"
#include "common/output_paths.h"
#include "temp_dir.h"

namespace fbmr {
namespace {

namespace fs = std::filesystem;

void touch(const std::string& path) { std::ofstream(path) << "x"; }

TEST(OutputPaths, OutputThatIsAnInputIsRefusedByNameAndByLink) {
  testing::TempDir dir;
  const std::string recording = dir.file("r.h5");
  touch(recording);
  EXPECT_THROW(checkOutputPath({"--out", recording}, {{"--from", recording}}), IoError);
  // The same file under another spelling and through a symbolic link.
  const std::string spelled = dir.file("./sub/../r.h5");
  fs::create_directories(dir.file("sub"));
  EXPECT_THROW(checkOutputPath({"--out", spelled}, {{"--from", recording}}), IoError);
  fs::create_symlink(recording, dir.file("link.h5"));
  try {
    checkOutputPath({"--out", dir.file("link.h5")}, {{"--from", recording}});
    ADD_FAILURE() << "a link to the input was accepted";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("is the same file as the input --from " + recording), std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(checkOutputPath({"--out", dir.file("avg.h5")}, {{"--from", recording}}));
}

TEST(OutputPaths, MissingDirectoryIsRefusedBeforeTheWork) {
  testing::TempDir dir;
  try {
    checkOutputPath({"--pack", dir.file("missing/bed.h5")}, {});
    ADD_FAILURE() << "a missing directory was accepted";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
}

// RLIMIT_FSIZE as a full disk: writes beyond it fail with EFBIG (SIGXFSZ ignored, as runStage does).
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &saved_);
    previous_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit limited = saved_;
    limited.rlim_cur = bytes;
    setrlimit(RLIMIT_FSIZE, &limited);
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &saved_);
    std::signal(SIGXFSZ, previous_);
  }

 private:
  rlimit saved_{};
  void (*previous_)(int) = nullptr;
};

TEST(OutputFile, AFileThatDoesNotFitFailsOnceAndLeavesNothing) {
  testing::TempDir dir;
  const std::string path = dir.file("map.h5");
  const std::vector<double> values(1 << 17, 1.0);  // 1 MiB
  bool failed = false;
  {
    FileSizeLimit limit(64 * 1024);
    try {
      h5::OutputFile out(path);
      h5::writeDoubles(out.root(), "values", {values.size()}, values.data(), "1");
      out.commit();
    } catch (const IoError&) {
      failed = true;
    } catch (const ResourceError&) {
      failed = true;
    }
  }
  EXPECT_TRUE(failed);
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".partial"));
}

TEST(OutputFile, CommitFailingAtTheCloseIsOneErrorAndNoSecondClose) {
  // The dataset is written while no limit holds; the close then flushes the metadata HDF5 has held
  // (object headers, heaps), and a write ending beyond the limit fails (EFBIG) even where the file
  // is already longer.
  testing::TempDir dir;
  const std::string path = dir.file("small.h5");
  const std::vector<double> values(512, 2.0);
  bool failedAtCommit = false;
  {
    h5::OutputFile out(path);
    h5::writeDoubles(out.root(), "values", {values.size()}, values.data(), "1");
    FileSizeLimit limit(1024);
    try {
      out.commit();
    } catch (const ResourceError& e) {
      failedAtCommit = true;
      EXPECT_NE(std::string(e.what()).find("nothing was committed"), std::string::npos) << e.what();
    } catch (const IoError& e) {
      failedAtCommit = true;
      EXPECT_NE(std::string(e.what()).find("nothing was committed"), std::string::npos) << e.what();
    }
  }  // the destructor runs after the failed close: it must not close the id again
  EXPECT_TRUE(failedAtCommit);
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".partial"));
}

}  // namespace
}  // namespace fbmr
