// Unit tests of simulate/output/output_schedule.cpp: frame counts, MR window layout, the merged
// event order and the timing checks.
#include "simulate/output/output_schedule.h"
#include "tests/support/expect_message.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/errors.h"
#include "common/scene.h"

namespace fbmr {
namespace {

using testing::expectContains;

OutputSchedule schedule(const std::string& toml, const std::vector<std::string>& overrides = {}) {
  return OutputSchedule::fromScene(Scene::fromString(toml, "s.toml", overrides));
}

std::string scheduleError(const std::string& toml, const std::vector<std::string>& overrides = {}) {
  try {
    (void)schedule(toml, overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::vector<OutputEvent> drain(OutputSchedule& s) {
  std::vector<OutputEvent> events;
  while (auto e = s.next()) events.push_back(*e);
  return events;
}

TEST(OutputSchedule, FrameCountIncludesTheEnd) {
  // t = 0.5, 0.51, ..., 1.0: 51 frames (the end itself is a frame).
  OutputSchedule s = schedule("[run]\nduration_s = 1.0\nsettle_s = 0.5\n[output.frames]\ninterval_s = 0.01\n");
  EXPECT_EQ(s.frameCount(), 51u);
  EXPECT_FALSE(s.mr().has_value());
  const auto events = drain(s);
  ASSERT_EQ(events.size(), 51u);
  for (std::size_t j = 0; j < events.size(); ++j) {
    EXPECT_EQ(events[j].kind, OutputEvent::Kind::frame);
    EXPECT_NEAR(events[j].time_s, 0.5 + 0.01 * j, 1e-12) << "frame " << j;
  }
  EXPECT_NEAR(s.lastEventTime_s(), 1.0, 1e-12);
  EXPECT_FALSE(s.next().has_value()) << "stays exhausted";
}

TEST(OutputSchedule, FrameCountVariants) {
  EXPECT_EQ(schedule("[run]\nduration_s = 1.005\nsettle_s = 0.5\n").frameCount(), 51u) << "partial interval";
  EXPECT_EQ(schedule("[run]\nduration_s = 0.2\n[output.frames]\ninterval_s = 0.05\n").frameCount(), 5u);
  EXPECT_EQ(schedule("[run]\nduration_s = 0.3\n[output.frames]\ninterval_s = 0.1\n").frameCount(), 4u)
      << "0.3 / 0.1 = 2.9999999999999996 in binary: the end frame is still included";
  EXPECT_EQ(schedule("[run]\nduration_s = 0.5\nsettle_s = 0.5\n").frameCount(), 1u) << "settle = duration";
  expectContains(scheduleError("[run]\nduration_s = 0.5\nsettle_s = 0.6\n"),
                 {"s.toml: run.settle_s = 0.6", "must not exceed run.duration_s = 0.5"});
}

const char* c_mrScene =
    "[run]\nduration_s = 0.6\nsettle_s = 0.5\n[output.frames]\ninterval_s = 0.01\n"
    "[map]\nnz = 4\n[mr]\naverages = 2\n";

TEST(OutputSchedule, MrWindowLayout) {
  OutputSchedule s = schedule(c_mrScene);
  ASSERT_TRUE(s.mr().has_value());
  const MrWindowLayout& m = *s.mr();
  EXPECT_EQ(m.windows, 8u) << "averages x nz = 2 x 4";
  EXPECT_EQ(m.samplesPerWindow, 339u) << "3.38 ms / 10 us + 1";
  EXPECT_EQ(m.excitationInterval_s, 0.01);
  EXPECT_EQ(m.sampleInterval_s, 1e-5);
  EXPECT_EQ(m.firstExcitation_s, 0.5);
  EXPECT_NEAR(m.windowStart_s(3), 0.53, 1e-15);
  EXPECT_NEAR(m.sampleTime_s(3, 338), 0.53338, 1e-15);
  EXPECT_NEAR(s.lastEventTime_s(), 0.6, 1e-12) << "the last frame is later than the last sample";
}

TEST(OutputSchedule, DefaultMrHas339SamplesAndAveragesTimesNzWindows) {
  OutputSchedule s = schedule("[mr]\n", {"run.duration_s=21"});
  ASSERT_TRUE(s.mr().has_value());
  EXPECT_EQ(s.mr()->samplesPerWindow, 339u);
  EXPECT_EQ(s.mr()->windows, 32u * 64u);
}

TEST(OutputSchedule, EventsInTimeOrderFramesFirstOnTies) {
  OutputSchedule s = schedule(c_mrScene);
  const auto events = drain(s);
  ASSERT_EQ(events.size(), 11u + 8u * 339u);
  std::size_t frames = 0, samples = 0, ties = 0;
  std::uint32_t window = 0, sample = 0;
  for (std::size_t i = 0; i < events.size(); ++i) {
    const OutputEvent& e = events[i];
    if (i > 0) {
      ASSERT_LE(events[i - 1].time_s, e.time_s) << "event " << i << " is earlier than event " << i - 1;
      if (events[i - 1].time_s == e.time_s) {
        ++ties;
        ASSERT_EQ(events[i - 1].kind, OutputEvent::Kind::frame) << "on a tie the frame comes first (event " << i << ")";
        ASSERT_EQ(e.kind, OutputEvent::Kind::mrSample);
      }
    }
    if (e.kind == OutputEvent::Kind::frame) {
      EXPECT_NEAR(e.time_s, 0.5 + 0.01 * frames, 1e-12);
      ++frames;
    } else {
      ASSERT_EQ(e.window, window) << "event " << i;
      ASSERT_EQ(e.sample, sample) << "event " << i;
      ASSERT_NEAR(e.time_s, 0.5 + 0.01 * window + 1e-5 * sample, 1e-12);
      ++samples;
      if (++sample == 339) {
        sample = 0;
        ++window;
      }
    }
  }
  EXPECT_EQ(frames, 11u);
  EXPECT_EQ(samples, 8u * 339u);
  EXPECT_EQ(ties, 8u) << "every excitation coincides with a frame";
  EXPECT_EQ(events[0].kind, OutputEvent::Kind::frame);
  EXPECT_EQ(events[1].kind, OutputEvent::Kind::mrSample);
}

TEST(OutputSchedule, DurationTooShortForTheWindows) {
  // 2048 excitations from t = 0: the last ends at 2047 x 0.01 + 0.00338 = 20.47338 s.
  const std::string e = scheduleError("[mr]\n", {"run.duration_s=1.0"});
  expectContains(e, {"s.toml: run.duration_s = 1", "too short for 2048 excitations", "needs at least 20.4734 s"});
  // Exactly long enough is fine.
  EXPECT_EQ(scheduleError("[run]\nduration_s = 0.57338\nsettle_s = 0.5\n[map]\nnz = 4\n[mr]\naverages = 2\n"), "");
  expectContains(scheduleError("[run]\nduration_s = 0.573\nsettle_s = 0.5\n[map]\nnz = 4\n[mr]\naverages = 2\n"),
                 {"run.duration_s = 0.573", "too short for 8 excitations", "needs at least 0.57338 s"});
}

TEST(OutputSchedule, AMemberPublishesItsBlockOfTheScheduleNumberedGlobally) {
  // 8 excitations in 3 members: blocks [0, 2), [2, 5), [5, 8) (floor(k N / M), common/study.h).
  const std::vector<std::pair<std::uint32_t, std::uint32_t>> blocks{{0, 2}, {2, 5}, {5, 8}};
  std::vector<std::uint32_t> seen;
  for (std::uint32_t k = 0; k < 3; ++k) {
    OutputSchedule s = schedule(c_mrScene, {"study.members=3", "study.member=" + std::to_string(k)});
    ASSERT_TRUE(s.mr().has_value());
    EXPECT_EQ(s.mr()->firstWindow, blocks[k].first);
    EXPECT_EQ(s.mr()->endWindow(), blocks[k].second);
    std::uint32_t window = blocks[k].first;
    for (const OutputEvent& e : drain(s)) {
      if (e.kind != OutputEvent::Kind::mrSample) continue;
      if (e.sample == 0) {
        ASSERT_EQ(e.window, window) << "member " << k;
        seen.push_back(e.window);
        ++window;
      }
      // The member's own run: its first window starts at settle_s.
      ASSERT_NEAR(e.time_s, 0.5 + 0.01 * (e.window - blocks[k].first) + 1e-5 * e.sample, 1e-12);
    }
    EXPECT_EQ(window, blocks[k].second);
  }
  EXPECT_EQ(seen, (std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5, 6, 7})) << "the blocks partition the schedule";
}

TEST(OutputSchedule, StopAfterMrEndsTheRunWithTheLastWindow) {
  // Member 1 of 2 of 8 excitations: windows 4-7 from t = 0.5, the last ending at
  // 0.5 + 3 x 0.01 + 0.00338 = 0.53338 s, whatever run.duration_s says.
  OutputSchedule s =
      schedule(c_mrScene, {"run.stop_after_mr=true", "run.duration_s=100", "study.members=2", "study.member=1"});
  EXPECT_NEAR(s.duration_s(), 0.53338, 1e-12);
  EXPECT_EQ(s.frameCount(), 4u) << "frames at 0.50, 0.51, 0.52, 0.53";
  EXPECT_NEAR(s.lastEventTime_s(), 0.53338, 1e-12);
  EXPECT_EQ(schedule(c_mrScene).duration_s(), 0.6) << "without it the run ends at run.duration_s";
  expectContains(scheduleError("[run]\nstop_after_mr = true\n"), {"s.toml: run.stop_after_mr = true", "no [mr] table"});
  expectContains(scheduleError(c_mrScene, {"study.members=9"}),
                 {"study.members = 9", "more members than the 8 excitations"});
}

TEST(OutputSchedule, AFrameIntervalTooSmallToCountIsRefused) {
  expectContains(scheduleError("[run]\nduration_s = 1e30\n[output.frames]\ninterval_s = 1e-300\n"),
                 {"output.frames.interval_s = 1e-300", "more than can be counted"});
}

TEST(OutputSchedule, WindowMustBeShorterThanTheExcitationInterval) {
  const std::string equal = scheduleError("[run]\nduration_s = 100.0\n[mr]\nwindow_s = 0.01\n");
  expectContains(equal, {"s.toml: mr.window_s = 0.01", "must be shorter than mr.excitation_interval_s = 0.01"});
  expectContains(scheduleError("[run]\nduration_s = 100.0\n[mr]\nwindow_s = 0.02\n"), {"must be shorter than"});
}

TEST(OutputSchedule, WindowMustBeAWholeNumberOfSamples) {
  const std::string e = scheduleError("[run]\nduration_s = 100.0\n[mr]\nwindow_s = 3.385e-3\n");
  expectContains(e, {"s.toml: mr.window_s = 0.003385", "must be a whole number of mr.sample_interval_s = 1e-05"});
  OutputSchedule ok = schedule("[run]\nduration_s = 100.0\n[mr]\nwindow_s = 2e-3\nsample_interval_s = 2e-5\n");
  EXPECT_EQ(ok.mr()->samplesPerWindow, 101u);
}

}  // namespace
}  // namespace fbmr
