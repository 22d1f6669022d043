// The progress line on stderr (brief: simulated time, steps/s, ETA): the rate carries its unit and
// the extra text follows it, with no stray words; after a restart the ETA counts from the restart.
#include "common/progress.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace fbmr {
namespace {

TEST(Progress, TheLineShowsDoneOfTotalTheRateWithItsUnitTheEtaAndTheExtraText) {
  ProgressReporter progress("simulate", "t [s]", 0.2, "steps/s", 0.0);
  testing::internal::CaptureStderr();
  progress.update(0.05, 1000.0, "dP 150.0 Pa");
  const std::string line = testing::internal::GetCapturedStderr();
  EXPECT_EQ(line.rfind("simulate: t [s] 0.05 / 0.2 (25.0 %), ", 0), 0u) << line;
  EXPECT_NE(line.find(" steps/s, elapsed "), std::string::npos) << line;
  EXPECT_NE(line.find(", ETA "), std::string::npos) << line;
  EXPECT_NE(line.find("s, dP 150.0 Pa\n"), std::string::npos) << line;
}

// A restarted run's ETA is its rate since the restart applied to what is left: one that resumed at
// 1 s of 1e6 s and has done 1e-9 s more has an ETA of 1e15 times its elapsed time (hours on any
// clock), and none at all before it has done anything.
TEST(Progress, ARestartedRunsEtaCountsOnlyTheWorkSinceTheRestart) {
  ProgressReporter progress("simulate", "t [s]", 1e6, "steps/s", 0.0);
  progress.startAt(1.0);
  testing::internal::CaptureStderr();
  progress.update(1.0, 0.0);
  progress.update(1.0 + 1e-9, 1.0);
  std::string lines = testing::internal::GetCapturedStderr();
  const std::string first = lines.substr(0, lines.find('\n')), second = lines.substr(lines.find('\n') + 1);
  EXPECT_NE(first.find(", ETA ?"), std::string::npos) << first;
  const std::string eta = second.substr(second.find(", ETA ") + 6);
  EXPECT_NE(eta.find('h'), std::string::npos) << second;
}

TEST(Progress, AStreamOfUnknownLengthShowsNoPercentageOrEta) {
  ProgressReporter progress("average", "frames", NAN, "frames/s", 0.0);
  testing::internal::CaptureStderr();
  progress.update(3.0, 3.0);
  const std::string line = testing::internal::GetCapturedStderr();
  EXPECT_EQ(line.rfind("average: frames 3, ", 0), 0u) << line;
  EXPECT_NE(line.find(" frames/s, elapsed "), std::string::npos) << line;
  EXPECT_EQ(line.find('%'), std::string::npos) << line;
  EXPECT_EQ(line.find("ETA"), std::string::npos) << line;
}

}  // namespace
}  // namespace fbmr
