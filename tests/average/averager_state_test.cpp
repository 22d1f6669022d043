// Unit tests of average/averager_state.cpp: an averager saved at a checkpoint and loaded into a
// fresh one continues to exactly the maps of the uninterrupted averager (docs/stream.md,
// "Checkpoints"), over more than one particle block; states of another scene or other methods
// are refused.
#include "average/averager_state.h"

#include <gtest/gtest.h>

#include <cstring>

#include "common/errors.h"
#include "common/provenance.h"
#include "common/rng.h"
#include "tests/common/temp_dir.h"
#include "tests/support/expect_message.h"

namespace fbmr {
namespace {

const std::vector<AveragingMethod> c_all = {AveragingMethod::frame1, AveragingMethod::frame2,
                                            AveragingMethod::particleTophat, AveragingMethod::particleGaussian,
                                            AveragingMethod::particleVolumeGaussian};

Scene sceneWith(const std::vector<std::string>& overrides = {}) {
  return Scene::fromString("[slice]\ntophat_halfwidth_m = 2.5e-3\n", "test.toml", overrides);
}

// Frame f of n particles spread over the grid and the slice, with velocities varying by frame.
struct Frame {
  std::vector<double> position, velocity, radius;
  Frame(std::size_t n, std::uint64_t f) {
    for (std::size_t i = 0; i < n; ++i) {
      const double u = static_cast<double>((i * 7919 + f * 104729) % 10007) / 10007.0;
      const double w = static_cast<double>((i * 6151 + f * 3571) % 9973) / 9973.0;
      position.insert(position.end(), {-0.02 + 0.04 * u, -4e-3 + 8e-3 * w, 0.066 * w});
      velocity.insert(velocity.end(), {0.0, 0.0, 0.3 * (u - 0.5) + 1e-3 * static_cast<double>(f)});
      radius.push_back(0.55e-3 + 0.1e-3 * u);
    }
  }
  FrameData data() const { return {position, velocity, radius}; }
};

bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(AveragerState, SavedAndLoadedMidwayContinuesBitForBit) {
  fbmr::testing::TempDir dir;
  const Scene scene = sceneWith();
  const MapGrid grid = MapGrid::fromScene(scene);
  constexpr std::size_t n = 9000;  // two particle blocks of 8192
  constexpr std::uint64_t frames = 6, half = 4;
  Averager whole(grid, SliceConfig::fromScene(scene), c_all), first(grid, SliceConfig::fromScene(scene), c_all);
  for (std::uint64_t f = 0; f < frames; ++f) whole.addFrame(Frame(n, f).data());
  for (std::uint64_t f = 0; f < half; ++f) first.addFrame(Frame(n, f).data());
  const StreamPosition at{half, 0, 0, 2};
  saveAveragerState(dir.file("state.h5"), first, scene, Provenance{}, at);

  Averager resumed(grid, SliceConfig::fromScene(scene), c_all);
  EXPECT_EQ(loadAveragerState(dir.file("state.h5"), scene, resumed), at);
  EXPECT_EQ(resumed.frames(), half);
  for (std::uint64_t f = half; f < frames; ++f) resumed.addFrame(Frame(n, f).data());
  EXPECT_EQ(resumed.frames(), frames);
  EXPECT_EQ(resumed.outsideGrid(), whole.outsideGrid());
  const auto a = resumed.maps(), b = whole.maps();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t m = 0; m < a.size(); ++m) {
    std::size_t defined = 0;
    for (double v : b[m].velocity_m_s) defined += v == v;
    EXPECT_GT(defined, 100u) << b[m].method;
    EXPECT_TRUE(sameBits(a[m].velocity_m_s, b[m].velocity_m_s)) << a[m].method;
    EXPECT_TRUE(sameBits(a[m].weight, b[m].weight)) << a[m].method;
  }
}

TEST(AveragerState, RefusesAnotherSceneOrOtherMethods) {
  fbmr::testing::TempDir dir;
  const Scene scene = sceneWith();
  const MapGrid grid = MapGrid::fromScene(scene);
  Averager a(grid, SliceConfig::fromScene(scene), c_all);
  a.addFrame(Frame(10, 0).data());
  saveAveragerState(dir.file("state.h5"), a, scene, Provenance{}, {1, 0, 0, 1});

  const Scene other = sceneWith({"slice.tophat_halfwidth_m=3e-3"});
  Averager otherSlice(grid, SliceConfig::fromScene(other), c_all);
  fbmr::testing::expectContains(
      fbmr::testing::messageOf<IoError>([&] { loadAveragerState(dir.file("state.h5"), other, otherSlice); }),
      {"state.h5: saved for another scene (slice.tophat_halfwidth_m is 'tophat_halfwidth_m = 0.0025' there, "
       "'tophat_halfwidth_m = 0.003' here)"});
  Averager fewer(grid, SliceConfig::fromScene(scene), {AveragingMethod::frame1});
  fbmr::testing::expectContains(
      fbmr::testing::messageOf<IoError>([&] { loadAveragerState(dir.file("state.h5"), scene, fewer); }),
      {"state.h5: /averager: saved for --methods frame1,frame2,", "this run asks for frame1"});
  EXPECT_EQ(fewer.frames(), 0u);
}

}  // namespace
}  // namespace fbmr
