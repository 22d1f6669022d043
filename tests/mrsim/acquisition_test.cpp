#include "mrsim/acquisition.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>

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
