#include "mrsim/acquisition.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "common/errors.h"
#include "common/rng.h"
#include "mr_test_support.h"

namespace fbmr::mr {

namespace {
test::Motion3 still(std::size_t, double) { return {0.001, 0.0, 0.02, 0, 0, 0}; }

SnapshotView sample(const SequenceParams& p, std::uint32_t w, std::uint32_t s, const std::vector<double>& pos,
                    const std::vector<double>& rad) {
  SnapshotView v{};
  v.header.particleCount = pos.size() / 3;
  v.header.windowIndex = w;
  v.header.sampleIndex = s;
  v.header.samplesPerWindow = static_cast<std::uint32_t>(p.samplesPerWindow());
  v.header.sampleInterval_s = p.sampleInterval_s;
  v.position = pos;
  if (s == 0) v.radius = rad;
  return v;
}
}  // namespace

TEST(Acquisition, EachLineIsVisitedExactlyAveragesTimes) {
  const SequenceParams p = SequenceParams::fromScene(test::scene({"mr.averages=3"}));
  Acquisition acq(p, "test");
  test::feedAll(acq, p, 1, still);
  EXPECT_TRUE(acq.complete());
  EXPECT_NO_THROW(acq.checkComplete());
  for (auto v : acq.kspace().visits) EXPECT_EQ(v, 3);
  EXPECT_EQ(acq.stats().excitations, 3u * 64u);
  EXPECT_EQ(acq.stats().particleIntervals, 3u * 64u * 338u);
}

TEST(Acquisition, StreamLayoutMustMatchTheScene) {
  const SequenceParams p = SequenceParams::fromScene(test::scene());
  Acquisition acq(p, "tcp://x");
  std::vector<double> pos{0.0, 0.0, 0.02}, rad{0.6e-3};
  SnapshotView v = sample(p, 0, 0, pos, rad);
  v.header.samplesPerWindow = 300;
  EXPECT_THROW(acq.add(v), InputError);
  v = sample(p, 0, 0, pos, rad);
  v.header.sampleInterval_s = 2e-5;
  EXPECT_THROW(acq.add(v), InputError);
}

TEST(Acquisition, OutOfOrderSamplesAndShortStreamsAreErrors) {
  const SequenceParams p = SequenceParams::fromScene(test::scene());
  std::vector<double> pos{0.0, 0.0, 0.02}, rad{0.6e-3};
  {
    Acquisition acq(p, "test");
    acq.add(sample(p, 0, 0, pos, rad));
    EXPECT_THROW(acq.add(sample(p, 0, 2, pos, rad)), ProtocolError);
  }
  {
    Acquisition acq(p, "test");
    test::feedWindow(acq, p, 0, 1, still);
    EXPECT_THROW(test::feedWindow(acq, p, 2, 1, still), ProtocolError) << "window 1 is missing";
  }
  {
    Acquisition acq(p, "test");
    test::feedWindow(acq, p, 0, 1, still);
    EXPECT_THROW(acq.checkComplete(), InputError);
  }
}

TEST(Acquisition, ExtraWindowsAreIgnoredAndCounted) {
  const SequenceParams p = SequenceParams::fromScene(test::scene());
  Acquisition acq(p, "test");
  test::feedAll(acq, p, 1, still);
  const auto re = acq.kspace().re;
  test::feedWindow(acq, p, static_cast<std::uint32_t>(acq.required()), 1, still);
  EXPECT_EQ(acq.ignoredWindows(), 1u);
  EXPECT_EQ(acq.kspace().re, re);
}

// A particle moving through the map along z (a time-dependent signal per excitation).
test::Motion3 rising(std::size_t, double t) { return {0.004, 0.0, 0.01 + 0.05 * t, 0, 0, 0.05}; }

double maxAbs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// Members of one schedule acquire disjoint blocks that together are the single run: their
// visits add to mr.averages per line and their k-space to the single run's (same excitations).
TEST(Acquisition, MembersTogetherAcquireTheSingleRun) {
  const std::vector<std::string> keys{"map.nz=16", "mr.averages=3"};
  const SequenceParams p = SequenceParams::fromScene(test::scene(keys));
  Acquisition single(p, "single");
  test::feedAll(single, p, 1, rising);
  for (int members : {2, 3, 5}) {
    std::vector<double> re(single.kspace().re.size(), 0.0), im(re.size(), 0.0);
    std::vector<std::int64_t> visits(16, 0);
    std::uint64_t excitations = 0;
    for (int k = 0; k < members; ++k) {
      auto memberKeys = keys;
      memberKeys.push_back("study.members=" + std::to_string(members));
      memberKeys.push_back("study.member=" + std::to_string(k));
      const SequenceParams pk = SequenceParams::fromScene(test::scene(memberKeys));
      Acquisition member(pk, "member");
      test::feedAll(member, pk, 1, rising);
      EXPECT_NO_THROW(member.checkComplete());
      EXPECT_EQ(member.ignoredWindows(), 48u - member.required());
      for (std::size_t i = 0; i < re.size(); ++i) re[i] += member.kspace().re[i], im[i] += member.kspace().im[i];
      for (std::size_t l = 0; l < visits.size(); ++l) visits[l] += member.kspace().visits[l];
      excitations += member.stats().excitations;
    }
    EXPECT_EQ(excitations, 48u);
    EXPECT_EQ(visits, single.kspace().visits) << members << " members";
    for (auto v : visits) EXPECT_EQ(v, 3);
    double dre = 0.0, dim = 0.0;
    for (std::size_t i = 0; i < re.size(); ++i)
      dre = std::max(dre, std::abs(re[i] - single.kspace().re[i])),
      dim = std::max(dim, std::abs(im[i] - single.kspace().im[i]));
    EXPECT_LE(dre, 1e-12 * maxAbs(single.kspace().re)) << members << " members";
    EXPECT_LE(dim, 1e-12 * maxAbs(single.kspace().im)) << members << " members";
  }
}

// Sequential order in contiguous blocks: member k of 2 acquires lines 8k to 8k + 7 of 16; a
// random_permutation member of whole averages visits every line once per average.
TEST(Acquisition, MembersTakeContiguousBlocks) {
  for (int k : {0, 1}) {
    const SequenceParams p = SequenceParams::fromScene(test::scene(
        {"map.nz=16", "mr.phase_order=sequential", "study.members=2", "study.member=" + std::to_string(k)}));
    Acquisition acq(p, "test");
    test::feedAll(acq, p, 1, still);
    for (int l = 0; l < 16; ++l)
      EXPECT_EQ(acq.kspace().visits[l], l / 8 == k ? 1 : 0) << "member " << k << " line " << l;
  }
  const SequenceParams p =
      SequenceParams::fromScene(test::scene({"map.nz=16", "mr.averages=4", "study.members=2", "study.member=1"}));
  Acquisition acq(p, "test");
  test::feedAll(acq, p, 1, still);
  for (auto v : acq.kspace().visits) EXPECT_EQ(v, 2);
}

TEST(Acquisition, AMemberMissingWindowsOfItsBlockIsIncomplete) {
  const SequenceParams p = SequenceParams::fromScene(test::scene({"map.nz=16", "study.members=2", "study.member=1"}));
  Acquisition acq(p, "test");
  for (std::uint32_t w = 0; w < 12; ++w) test::feedWindow(acq, p, w, 1, still);
  try {
    acq.checkComplete();
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("windows 8 to 15 of the 16"), std::string::npos) << e.what();
  }
}

// Fixed particle blocks summed in order: the k-space does not depend on the thread count.
TEST(Acquisition, ResultDoesNotDependOnThreadCount) {
  const SequenceParams p = SequenceParams::fromScene(test::scene({"map.nz=8"}));
  const std::size_t n = 9000;  // above the size at which the loops go parallel
  auto motion = [](std::size_t i, double t) {
    const double x = 0.04 * (uniform01(3, RngStream::initialPositionX, i) - 0.5);
    const double y = 0.004 * (uniform01(3, RngStream::initialPositionY, i) - 0.5);
    const double z = 0.03 * uniform01(3, RngStream::initialPositionZ, i);
    return test::Motion3{x, y, std::fmod(z + 0.2 * t, 0.03), 0, 0, 0.2};
  };
  std::vector<double> re[2], im[2];
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    Acquisition acq(p, "test");
    test::feedAll(acq, p, n, motion);
    re[threads - 1] = acq.kspace().re;
    im[threads - 1] = acq.kspace().im;
  }
  EXPECT_EQ(re[0], re[1]);
  EXPECT_EQ(im[0], im[1]);
}

}  // namespace fbmr::mr
