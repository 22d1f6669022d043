// The pair blocks' split between threads (simulate/dem/pair_schedule.h): runs of the asked shares
// of the cost, at the nearest block boundary, and shares that converge to the threads' speeds.
#include "simulate/dem/pair_schedule.h"

#include <gtest/gtest.h>

#include <cstddef>
#include <vector>

namespace fbmr::dem {
namespace {

std::vector<double> prefixOf(const std::vector<double>& cost) {
  std::vector<double> prefix(cost.size() + 1, 0.0);
  for (std::size_t b = 0; b < cost.size(); ++b) prefix[b + 1] = prefix[b] + cost[b];
  return prefix;
}

TEST(SplitByCost, EqualSharesOfEqualBlocksSplitInTheMiddle) {
  const auto first = splitByCost(prefixOf(std::vector<double>(10, 1.0)), {0.5, 0.5});
  EXPECT_EQ(first, (std::vector<std::size_t>{0, 5, 10}));
}

TEST(SplitByCost, TheBoundaryNearestTheShareWins) {
  // Boundaries at cost 0, 1, 2, ..., 10: a share of 0.34 (3.4) goes to 3, 0.36 (3.6) to 4.
  const auto prefix = prefixOf(std::vector<double>(10, 1.0));
  EXPECT_EQ(splitByCost(prefix, {0.34, 0.66})[1], 3u);
  EXPECT_EQ(splitByCost(prefix, {0.36, 0.64})[1], 4u);
}

TEST(SplitByCost, UnequalBlocksAndThreeRuns) {
  // Costs 6, 1, 1, 1, 1, 1, 1 (total 12): thirds at 4 and 8 fall nearest boundaries 1 (6) and 3 (8).
  const auto first = splitByCost(prefixOf({6, 1, 1, 1, 1, 1, 1}), {1.0 / 3, 1.0 / 3, 1.0 / 3});
  EXPECT_EQ(first, (std::vector<std::size_t>{0, 1, 3, 7}));
}

TEST(SplitByCost, NoBlocksGiveEmptyRuns) {
  EXPECT_EQ(splitByCost({0.0}, {0.5, 0.5}), (std::vector<std::size_t>{0, 0, 0}));
  EXPECT_EQ(splitByCost({}, {1.0}), (std::vector<std::size_t>{0, 0}));
}

TEST(ThreadBalance, EqualSharesUntilEveryThreadIsMeasured) {
  ThreadBalance b;
  EXPECT_EQ(b.shares(2), (std::vector<double>{0.5, 0.5}));
  b.record(0, 10.0, 1.0);  // thread 1 not measured
  EXPECT_EQ(b.shares(2), (std::vector<double>{0.5, 0.5}));
}

TEST(ThreadBalance, SharesConvergeToTheThreadsSpeeds) {
  // Thread 1 does its cost at half the speed of thread 0: the time each takes for its share is
  // share / speed, and the shares that end the threads together are 2/3 and 1/3.
  ThreadBalance b;
  const double speed[2] = {2.0, 1.0};
  std::vector<double> shares = b.shares(2);
  for (int pass = 0; pass < 200; ++pass) {
    for (std::size_t t = 0; t < 2; ++t) b.record(t, shares[t], shares[t] / speed[t]);
    shares = b.shares(2);
  }
  EXPECT_NEAR(shares[0], 2.0 / 3.0, 1e-9);
  EXPECT_NEAR(shares[1], 1.0 / 3.0, 1e-9);
}

TEST(ThreadBalance, AThreadCountChangeStartsOverAndAnEmptyRunKeepsItsSpeed) {
  ThreadBalance b;
  b.shares(2);
  b.record(0, 1.0, 1.0);
  b.record(1, 1.0, 3.0);
  const std::vector<double> two = b.shares(2);
  EXPECT_NEAR(two[0], 0.75, 1e-12);
  b.record(0, 0.0, 1.0);  // an empty run says nothing about its thread's speed
  b.record(1, 1.0, 3.0);
  EXPECT_NEAR(b.shares(2)[0], 0.75, 1e-12);
  EXPECT_EQ(b.shares(3), (std::vector<double>(3, 1.0 / 3.0)));
}

}  // namespace
}  // namespace fbmr::dem
