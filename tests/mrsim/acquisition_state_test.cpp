// Unit tests of mrsim/acquisition_state.cpp: an acquisition saved at a checkpoint and loaded
// into a fresh one continues to exactly the k-space and counts of the uninterrupted acquisition
// (docs/stream.md, "Checkpoints"); states of another scene and saves inside a window are refused.
#include "mrsim/acquisition_state.h"

#include <gtest/gtest.h>

#include <cstring>

#include "common/errors.h"
#include "common/provenance.h"
#include "mr_test_support.h"
#include "tests/common/temp_dir.h"
#include "tests/support/expect_message.h"

namespace fbmr::mr {
namespace {

const std::vector<std::string> c_keys = {"map.nz=8", "mr.averages=2"};

// Particles rising through the slice at different speeds; one jumps, so the stats count drops.
test::Motion3 rising(std::size_t i, double t) {
  const double v = 0.02 * static_cast<double>(i % 5) - 0.03;
  const double jump = i == 7 && t > 1e-3 ? 0.01 : 0.0;
  return {-0.01 + 0.002 * static_cast<double>(i % 11),
          0.4e-3 * static_cast<double>(i % 3),
          0.028 + 1e-3 * i + v * t + jump,
          0.0,
          0.0,
          v};
}

bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(AcquisitionState, SavedAndLoadedMidwayContinuesBitForBit) {
  fbmr::testing::TempDir dir;
  const Scene scene = test::scene(c_keys);
  const SequenceParams p = SequenceParams::fromScene(scene);
  constexpr std::size_t n = 20;
  Acquisition whole(p, "test");
  test::feedAll(whole, p, n, rising);

  Acquisition first(p, "test");
  const std::uint32_t half = 11;  // inside the second average
  for (std::uint32_t w = 0; w < half; ++w) test::feedWindow(first, p, w, n, rising);
  const StreamPosition at{5, half * static_cast<std::uint64_t>(p.samplesPerWindow()), half, 3};
  saveAcquisitionState(dir.file("state.h5"), first, scene, Provenance{}, at);

  Acquisition resumed(p, "test");
  EXPECT_EQ(loadAcquisitionState(dir.file("state.h5"), scene, resumed), at);
  EXPECT_EQ(resumed.done(), half);
  for (std::uint32_t w = half; w < whole.required(); ++w) test::feedWindow(resumed, p, w, n, rising);

  EXPECT_TRUE(sameBits(resumed.kspace().re, whole.kspace().re));
  EXPECT_TRUE(sameBits(resumed.kspace().im, whole.kspace().im));
  EXPECT_EQ(resumed.kspace().visits, whole.kspace().visits);
  for (auto v : resumed.kspace().visits) EXPECT_EQ(v, 2) << "every line visited once per average";
  const AcquisitionStats &a = resumed.stats(), &b = whole.stats();
  EXPECT_EQ(a.excitations, b.excitations);
  EXPECT_EQ(a.particleExcitations, b.particleExcitations);
  EXPECT_EQ(a.contributing, b.contributing);
  EXPECT_GT(a.droppedJump, 0u);
  EXPECT_EQ(a.droppedJump, b.droppedJump);
  EXPECT_EQ(a.droppedCoilCrossing, b.droppedCoilCrossing);
  EXPECT_EQ(a.outsideCoil, b.outsideCoil);
  EXPECT_EQ(a.particleIntervals, b.particleIntervals);
  EXPECT_TRUE(sameBits(a.signalWeight, b.signalWeight));
  EXPECT_TRUE(sameBits(a.aliasedWeight, b.aliasedWeight));
  EXPECT_NO_THROW(resumed.checkComplete());
}

TEST(AcquisitionState, RefusesAStateOfAnotherScene) {
  fbmr::testing::TempDir dir;
  const Scene scene = test::scene(c_keys);
  const SequenceParams p = SequenceParams::fromScene(scene);
  Acquisition acq(p, "test");
  test::feedWindow(acq, p, 0, 3, rising);
  saveAcquisitionState(dir.file("state.h5"), acq, scene, Provenance{}, {0, 339, 1, 1});

  std::vector<std::string> otherKeys = c_keys;
  otherKeys.push_back("mr.seed=9");
  const Scene other = test::scene(otherKeys);
  const SequenceParams q = SequenceParams::fromScene(other);
  Acquisition fresh(q, "test");
  try {
    loadAcquisitionState(dir.file("state.h5"), other, fresh);
    FAIL() << "a state of another phase-encode seed must be refused";
  } catch (const IoError& e) {
    fbmr::testing::expectContains(e.what(),
                                  {"state.h5: saved for another scene (mr.seed is 'seed = 1' there, 'seed = 9' here)"});
  }
  EXPECT_EQ(fresh.done(), 0u) << "nothing loaded from a refused state";
}

TEST(AcquisitionState, RefusesToSaveInsideAWindow) {
  fbmr::testing::TempDir dir;
  const Scene scene = test::scene(c_keys);
  const SequenceParams p = SequenceParams::fromScene(scene);
  Acquisition acq(p, "test");
  std::vector<double> pos{0.0, 0.0, 0.03}, vel{0.0, 0.0, 0.0}, rad{0.6e-3};
  SnapshotView v{};
  v.header.particleCount = 1;
  v.header.samplesPerWindow = static_cast<std::uint32_t>(p.samplesPerWindow());
  v.header.sampleInterval_s = p.sampleInterval_s;
  v.position = pos;
  v.velocity = vel;
  v.radius = rad;
  acq.add(v);  // sample 0 of window 0: the window is open
  EXPECT_THROW(saveAcquisitionState(dir.file("state.h5"), acq, scene, Provenance{}, {0, 1, 0, 1}), ProtocolError);
}

}  // namespace
}  // namespace fbmr::mr
