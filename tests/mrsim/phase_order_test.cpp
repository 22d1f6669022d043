#include "mrsim/phase_order.h"

#include <gtest/gtest.h>

#include <vector>

namespace fbmr::mr {

TEST(PhaseOrder, RandomPermutationVisitsEveryLineOncePerAverage) {
  const int lines = 64, averages = 32;
  const PhaseEncodeOrder order(PhaseOrder::randomPermutation, lines, 7);
  std::vector<int> visits(lines, 0);
  for (int a = 0; a < averages; ++a) {
    std::vector<int> inAverage(lines, 0);
    for (int p = 0; p < lines; ++p) {
      const int l = order.line(static_cast<std::uint64_t>(a * lines + p));
      ASSERT_GE(l, 0);
      ASSERT_LT(l, lines);
      ++inAverage[static_cast<std::size_t>(l)];
      ++visits[static_cast<std::size_t>(l)];
    }
    for (int l = 0; l < lines; ++l)
      ASSERT_EQ(inAverage[static_cast<std::size_t>(l)], 1) << "average " << a << " line " << l;
  }
  for (int l = 0; l < lines; ++l) EXPECT_EQ(visits[static_cast<std::size_t>(l)], averages) << "line " << l;
}

TEST(PhaseOrder, PermutationsDifferBetweenAveragesAndSeedsButAreReproducible) {
  const PhaseEncodeOrder a(PhaseOrder::randomPermutation, 64, 1), b(PhaseOrder::randomPermutation, 64, 2);
  EXPECT_NE(a.permutation(0), a.permutation(1));
  EXPECT_NE(a.permutation(0), b.permutation(0));
  EXPECT_EQ(a.permutation(5), PhaseEncodeOrder(PhaseOrder::randomPermutation, 64, 1).permutation(5));
}

TEST(PhaseOrder, SequentialRunsFromMinusKmaxUp) {
  const PhaseEncodeOrder order(PhaseOrder::sequential, 64, 1);
  for (std::uint64_t e = 0; e < 200; ++e) EXPECT_EQ(order.line(e), static_cast<int>(e % 64));
}

TEST(PhaseOrder, RandomUniformStaysInRangeAndIsNotAPermutation) {
  const PhaseEncodeOrder order(PhaseOrder::randomUniform, 64, 1);
  std::vector<int> visits(64, 0);
  for (std::uint64_t e = 0; e < 64 * 32; ++e) {
    const int l = order.line(e);
    ASSERT_GE(l, 0);
    ASSERT_LT(l, 64);
    ++visits[static_cast<std::size_t>(l)];
  }
  bool unequal = false;
  for (int v : visits) unequal |= v != 32;
  EXPECT_TRUE(unequal) << "with replacement, some lines are visited more often than others";
}

}  // namespace fbmr::mr
