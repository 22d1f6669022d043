// Unit tests of simulate/output/step_trigger.h: the steps a trigger fires at, and a deferred
// event taken at the first step nothing holds it back.
#include "simulate/output/step_trigger.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace fbmr {
namespace {

std::vector<std::uint64_t> firings(const StepTrigger& t, std::uint64_t lastStep) {
  std::vector<std::uint64_t> steps;
  for (std::uint64_t k = 1; k <= lastStep; ++k)
    if (t.firesAt(k)) steps.push_back(k);
  return steps;
}

TEST(StepTrigger, FiresAtTheMultiplesOfItsPeriod) {
  EXPECT_EQ(firings(StepTrigger(3), 10), (std::vector<std::uint64_t>{3, 6, 9}));
  EXPECT_EQ(firings(StepTrigger(1), 4), (std::vector<std::uint64_t>{1, 2, 3, 4}));
  // Counted from step 0, not from where a restarted run begins.
  EXPECT_TRUE(StepTrigger(64).firesAt(640));
  EXPECT_FALSE(StepTrigger(64).firesAt(641));
}

TEST(StepTrigger, WithoutAPeriodNeverFires) {
  EXPECT_TRUE(firings(StepTrigger(), 100).empty());
  EXPECT_TRUE(firings(StepTrigger(0), 100).empty());
}

// Steps 1..lastStep, held back on the steps listed: the steps where the event is taken.
std::vector<std::uint64_t> taken(DeferredStepTrigger t, std::uint64_t lastStep,
                                 const std::vector<std::uint64_t>& held) {
  std::vector<std::uint64_t> steps;
  for (std::uint64_t k = 1; k <= lastStep; ++k) {
    const bool heldBack = std::find(held.begin(), held.end(), k) != held.end();
    if (t.takeAt(k, heldBack)) steps.push_back(k);
  }
  return steps;
}

TEST(DeferredStepTrigger, TakenOnTimeWhenNothingHoldsItBack) {
  EXPECT_EQ(taken(DeferredStepTrigger(StepTrigger(4)), 12, {}), (std::vector<std::uint64_t>{4, 8, 12}));
}

TEST(DeferredStepTrigger, WaitsOutAHoldThenFallsBackOnThePeriod) {
  // Due at 4, held at 4 and 5: taken at 6; due again at 8 as if never late.
  EXPECT_EQ(taken(DeferredStepTrigger(StepTrigger(4)), 12, {4, 5}), (std::vector<std::uint64_t>{6, 8, 12}));
  // Held across a whole period (steps 3..9 of period 3): one event at 10, not three.
  EXPECT_EQ(taken(DeferredStepTrigger(StepTrigger(3)), 12, {3, 4, 5, 6, 7, 8, 9}),
            (std::vector<std::uint64_t>{10, 12}));
  // A hold where nothing is due changes nothing.
  EXPECT_EQ(taken(DeferredStepTrigger(StepTrigger(5)), 10, {1, 2, 3}), (std::vector<std::uint64_t>{5, 10}));
}

TEST(DeferredStepTrigger, DefaultIsNeverDue) { EXPECT_TRUE(taken(DeferredStepTrigger(), 50, {}).empty()); }

}  // namespace
}  // namespace fbmr
