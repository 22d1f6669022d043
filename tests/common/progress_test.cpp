// The progress line on stderr (brief: simulated time, steps/s, ETA): the rate carries its unit and
// the extra text follows it, with no stray words.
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
