// Unit tests of average/averaging_methods.cpp and common/slice_weights.h: the paper's eq 1-6 on
// hand-built frames, over the default 64 x 64 MapGrid with the default SliceConfig.
#include "average/averaging_methods.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "common/errors.h"
#include "common/rng.h"
#include "common/slice_weights.h"

namespace fbmr {
namespace {

constexpr double c_pi = 3.14159265358979323846;
constexpr double c_tol = 1e-12;  // m/s: a handful of additions and one division

struct Particle {
  double x, y, z, vz, radius;
};

// One frame's arrays, built from particles.
struct Frame {
  std::vector<double> position, velocity, radius;
  explicit Frame(const std::vector<Particle>& ps) {
    for (const auto& p : ps) {
      position.insert(position.end(), {p.x, p.y, p.z});
      velocity.insert(velocity.end(), {0.01, -0.02, p.vz});  // x and y velocities are ignored
      radius.push_back(p.radius);
    }
  }
  FrameData data() const { return {position, velocity, radius}; }
};

const std::vector<AveragingMethod> c_all = {AveragingMethod::frame1, AveragingMethod::frame2,
                                            AveragingMethod::particleTophat, AveragingMethod::particleGaussian,
                                            AveragingMethod::particleVolumeGaussian};

std::vector<VelocityMap> average(const std::vector<Frame>& frames,
                                 const std::vector<AveragingMethod>& methods = c_all) {
  Averager a(MapGrid{}, SliceConfig{}, methods);
  for (const auto& f : frames) a.addFrame(f.data());
  return a.maps();
}

const VelocityMap& byName(const std::vector<VelocityMap>& maps, const std::string& name) {
  for (const auto& m : maps)
    if (m.method == name) return m;
  throw std::logic_error("no map " + name);
}

// Centre of voxel (m, n) of the default grid.
double cx(int m) { return MapGrid{}.centreX_m(m); }
double cz(int n) { return MapGrid{}.centreZ_m(n); }
std::size_t at(int m, int n) { return MapGrid{}.flatIndex(m, n); }

double gaussian(double y) { return std::exp(-y * y / (2.0 * 1.165e-3 * 1.165e-3)); }  // eq 5 by hand
double volume(double r) { return 4.0 / 3.0 * c_pi * r * r * r; }

TEST(SliceWeights, ClosedForms) {
  EXPECT_EQ(tophatWeight(0.0, 2.5e-3), 1.0);
  EXPECT_EQ(tophatWeight(-2.4999e-3, 2.5e-3), 1.0);
  EXPECT_EQ(tophatWeight(2.5e-3, 2.5e-3), 0.0) << "eq 3 is strict: |y| = halfwidth is outside";
  EXPECT_EQ(tophatWeight(-2.5e-3, 2.5e-3), 0.0);
  EXPECT_EQ(gaussianWeight(0.0, 1.165e-3), 1.0);
  EXPECT_NEAR(gaussianWeight(2.5e-3, 1.165e-3), 0.1, 1e-3 * 0.1) << "sigma = 1.165 mm gives 1/10 at 2.5 mm";
  EXPECT_NEAR(gaussianWeight(-1.165e-3, 1.165e-3), std::exp(-0.5), 1e-15);
  EXPECT_NEAR(sphereVolume(1e-3), 4.18879020478639e-9, 1e-22);
  EXPECT_NEAR(volumeGaussianWeight(1e-3, 1.165e-3, 6e-4), gaussian(1e-3) * volume(6e-4), 1e-14 * volume(6e-4));
}

TEST(Averager, OneParticleInOneVoxel) {
  const double y = 1e-3, r = 6e-4, v = 0.3;
  const auto maps = average({Frame({{cx(40), y, cz(10), v, r}})});
  ASSERT_EQ(maps.size(), 5u);
  const std::size_t p = at(40, 10);
  for (const auto& m : maps) {
    SCOPED_TRACE(m.method);
    EXPECT_NEAR(m.velocity_m_s[p], v, c_tol);
    EXPECT_TRUE(m.grid == MapGrid{});
    EXPECT_EQ(m.parameters.at("frames"), 1.0);
  }
  EXPECT_EQ(byName(maps, "frame1").weight[p], 1.0) << "frames with the voxel occupied";
  EXPECT_EQ(byName(maps, "frame2").weight[p], 1.0);
  EXPECT_EQ(byName(maps, "particle_tophat").weight[p], 1.0);
  EXPECT_NEAR(byName(maps, "particle_gaussian").weight[p], gaussian(y), 1e-15);
  EXPECT_NEAR(byName(maps, "particle_volume_gaussian").weight[p], gaussian(y) * volume(r), 1e-15 * volume(r));
  EXPECT_EQ(byName(maps, "particle_volume_gaussian").weightUnits, "m^3");
}

TEST(Averager, EmptyVoxelsAreNanWithWeightZero) {
  const auto maps = average({Frame({{cx(40), 0.0, cz(10), 0.3, 6e-4}})});
  const std::size_t p = at(40, 10);
  for (const auto& m : maps) {
    SCOPED_TRACE(m.method);
    std::size_t defined = 0;
    for (std::size_t i = 0; i < m.velocity_m_s.size(); ++i) {
      if (i == p) continue;
      ASSERT_TRUE(std::isnan(m.velocity_m_s[i])) << "pixel " << i << " = " << m.velocity_m_s[i];
      ASSERT_EQ(m.weight[i], 0.0) << "pixel " << i;
      defined += !std::isnan(m.velocity_m_s[i]);
    }
    EXPECT_EQ(defined, 0u);
  }
}

TEST(Averager, ParticleOnTheTophatEdge) {
  // |y| = 2.5 mm: out of the top-hat slice (eq 3 is strict) but weighted ~0.1 by the Gaussian.
  const auto maps =
      average({Frame({{cx(20), 2.5e-3, cz(5), -0.2, 6e-4}}), Frame({{cx(20), -2.5e-3, cz(5), -0.2, 6e-4}})});
  const std::size_t p = at(20, 5);
  for (const char* name : {"frame1", "frame2", "particle_tophat"}) {
    SCOPED_TRACE(name);
    EXPECT_TRUE(std::isnan(byName(maps, name).velocity_m_s[p]));
    EXPECT_EQ(byName(maps, name).weight[p], 0.0);
  }
  const VelocityMap& g = byName(maps, "particle_gaussian");
  EXPECT_NEAR(g.weight[p], 2 * 0.1, 1e-3 * 2 * 0.1) << "two particle-frames of weight 0.1 each";
  EXPECT_NEAR(g.velocity_m_s[p], -0.2, c_tol);
  EXPECT_NEAR(byName(maps, "particle_volume_gaussian").velocity_m_s[p], -0.2, c_tol);
}

TEST(Averager, TwoWeightedParticlesInOneVoxel) {
  const double yA = 0.0, vA = 0.1, rA = 5e-4;
  const double yB = 1.5e-3, vB = 0.4, rB = 7e-4;
  // Both inside the same voxel (x offsets well inside the 0.94 mm pixel).
  const auto maps = average({Frame({{cx(30) - 2e-4, yA, cz(20), vA, rA}, {cx(30) + 2e-4, yB, cz(20) + 3e-4, vB, rB}})});
  const std::size_t p = at(30, 20);
  const double gB = gaussian(yB);
  EXPECT_NEAR(byName(maps, "particle_tophat").velocity_m_s[p], (vA + vB) / 2, c_tol);
  EXPECT_EQ(byName(maps, "particle_tophat").weight[p], 2.0);
  EXPECT_NEAR(byName(maps, "frame1").velocity_m_s[p], (vA + vB) / 2, c_tol);
  EXPECT_NEAR(byName(maps, "particle_gaussian").velocity_m_s[p], (vA + gB * vB) / (1 + gB), c_tol);
  EXPECT_NEAR(byName(maps, "particle_gaussian").weight[p], 1 + gB, 1e-15);
  const double wA = volume(rA), wB = gB * volume(rB);
  EXPECT_NEAR(byName(maps, "particle_volume_gaussian").velocity_m_s[p], (wA * vA + wB * vB) / (wA + wB), c_tol);
  EXPECT_NEAR(byName(maps, "particle_volume_gaussian").weight[p], wA + wB, 1e-15 * (wA + wB));
  // The three particle weightings give three different answers here.
  EXPECT_GT(std::abs(byName(maps, "particle_gaussian").velocity_m_s[p] - (vA + vB) / 2), 0.01);
}

TEST(Averager, Frame1VersusFrame2) {
  // The voxel holds a particle (v = 0.2) in frames 0, 2, 4, 6, 8 of 10; otherwise the particle is
  // elsewhere. frame1 averages over the 5 occupied frames, frame2 over all 10 (eq 1).
  std::vector<Frame> frames;
  for (int k = 0; k < 10; ++k)
    frames.push_back(k % 2 == 0 ? Frame({{cx(12), 0.0, cz(7), 0.2, 6e-4}}) : Frame({{cx(50), 0.0, cz(40), 0.2, 6e-4}}));
  const auto maps = average(frames);
  const std::size_t p = at(12, 7);
  EXPECT_NEAR(byName(maps, "frame1").velocity_m_s[p], 0.2, c_tol);
  EXPECT_NEAR(byName(maps, "frame2").velocity_m_s[p], 0.1, c_tol);
  EXPECT_EQ(byName(maps, "frame1").weight[p], 5.0);
  EXPECT_EQ(byName(maps, "frame2").weight[p], 5.0);
  EXPECT_NEAR(byName(maps, "particle_tophat").velocity_m_s[p], 0.2, c_tol);
  EXPECT_EQ(byName(maps, "particle_tophat").weight[p], 5.0);
  EXPECT_EQ(byName(maps, "frame2").parameters.at("frames"), 10.0);
}

TEST(Averager, ParticleVersusFrameBasedAsInSection32) {
  // Frame 0: two particles in the voxel (v = 0.3 and 0.5); frame 1: one particle (v = 0.1).
  // Particle-based (eq 4): (0.3 + 0.5 + 0.1) / 3 = 0.3 -- frame 0 counts twice as much.
  // Frame-based (eq 1-2): ((0.3 + 0.5) / 2 + 0.1) / 2 = 0.25 -- both frames count equally.
  const auto maps = average({Frame({{cx(33), 0.0, cz(3), 0.3, 6e-4}, {cx(33), 1e-3, cz(3), 0.5, 6e-4}}),
                             Frame({{cx(33), -1e-3, cz(3), 0.1, 6e-4}})});
  const std::size_t p = at(33, 3);
  EXPECT_NEAR(byName(maps, "particle_tophat").velocity_m_s[p], 0.3, c_tol);
  EXPECT_EQ(byName(maps, "particle_tophat").weight[p], 3.0);
  EXPECT_NEAR(byName(maps, "frame1").velocity_m_s[p], 0.25, c_tol);
  EXPECT_NEAR(byName(maps, "frame2").velocity_m_s[p], 0.25, c_tol) << "occupied in every frame";
  EXPECT_EQ(byName(maps, "frame1").weight[p], 2.0);
}

TEST(Averager, ParticlesOutsideTheGridAreCounted) {
  const double nan = std::nan("");
  const Frame f({{0.05, 0.0, 0.01, 1.0, 6e-4},       // beyond the right edge
                 {0.0, 0.0, -0.001, 1.0, 6e-4},      // below the distributor
                 {0.0, 0.0, 0.1, 1.0, 6e-4},         // above the top
                 {nan, 0.0, 0.01, 1.0, 6e-4},        // not a position
                 {cx(32), 0.0, cz(0), 0.5, 6e-4}});  // inside
  Averager a(MapGrid{}, SliceConfig{}, c_all);
  a.addFrame(f.data());
  EXPECT_EQ(a.outsideGrid(), 4u);
  a.addFrame(f.data());
  EXPECT_EQ(a.outsideGrid(), 8u);
  EXPECT_EQ(a.frames(), 2u);
  for (const auto& m : a.maps()) {
    SCOPED_TRACE(m.method);
    EXPECT_NEAR(m.velocity_m_s[at(32, 0)], 0.5, c_tol) << "outside particles do not leak into any voxel";
    std::size_t defined = 0;
    for (double v : m.velocity_m_s) defined += !std::isnan(v);
    EXPECT_EQ(defined, 1u);
  }
}

TEST(Averager, SliceCentreShiftsTheSlice) {
  SliceConfig s;
  s.centreY_m = 3e-3;
  Averager a(MapGrid{}, s, {AveragingMethod::particleTophat, AveragingMethod::particleGaussian});
  const Frame f({{cx(10), 3e-3, cz(10), 0.7, 6e-4}, {cx(10), 0.0, cz(10), -0.7, 6e-4}});
  a.addFrame(f.data());
  const auto maps = a.maps();
  EXPECT_EQ(maps[0].weight[at(10, 10)], 1.0) << "only the particle at y = 3 mm is in the shifted top-hat";
  EXPECT_NEAR(maps[0].velocity_m_s[at(10, 10)], 0.7, c_tol);
  EXPECT_NEAR(maps[1].weight[at(10, 10)], 1.0 + gaussian(3e-3), 1e-15);
}

// A random frame of n particles over and around the grid.
Frame randomFrame(std::size_t n, std::uint64_t seed) {
  std::vector<Particle> ps(n);
  for (std::size_t i = 0; i < n; ++i) {
    auto u = [&](RngStream s) { return uniform01(seed, s, i); };
    ps[i] = {-0.025 + 0.05 * u(RngStream::initialPositionX), -0.006 + 0.012 * u(RngStream::initialPositionY),
             -0.002 + 0.072 * u(RngStream::initialPositionZ), -0.5 + u(RngStream::velocityJitter),
             4e-4 + 4e-4 * u(RngStream::packing)};
  }
  return Frame(ps);
}

TEST(Averager, IdenticalWithOneAndTwoThreads) {
  std::vector<Frame> frames;
  for (std::uint64_t k = 0; k < 4; ++k) frames.push_back(randomFrame(30000, 100 + k));
  const int before = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto one = average(frames);
  omp_set_num_threads(2);
  ASSERT_EQ(omp_get_max_threads(), 2);
  const auto two = average(frames);
  omp_set_num_threads(before);
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t k = 0; k < one.size(); ++k) {
    SCOPED_TRACE(one[k].method);
    const auto bytes = one[k].velocity_m_s.size() * sizeof(double);
    EXPECT_EQ(std::memcmp(one[k].velocity_m_s.data(), two[k].velocity_m_s.data(), bytes), 0)
        << "velocity maps differ between 1 and 2 threads";
    EXPECT_EQ(std::memcmp(one[k].weight.data(), two[k].weight.data(), bytes), 0)
        << "weight maps differ between 1 and 2 threads";
  }
  // The frame set is not trivial: most pixels are defined.
  std::size_t defined = 0;
  for (double v : byName(one, "particle_gaussian").velocity_m_s) defined += !std::isnan(v);
  EXPECT_GT(defined, 3000u) << "x in +-25 mm covers 54 of the 64 columns";
}

// Every registry row is the composition it declares: its map equals a direct evaluation of
// kernel (eq 3 or 5) x particle weight (1 or eq 6's volume) x normalisation (eq 4, or eq 2 per
// frame then eq 1 over occupied or all frames), written here without the averager's blocks or
// channels, on random frames that leave some voxels empty in some frames.
TEST(AveragingMethods, EachRegistryRowIsItsComposition) {
  std::vector<Frame> frames;
  for (std::uint64_t k = 0; k < 5; ++k) frames.push_back(randomFrame(6000, 300 + k));
  const MapGrid grid;
  const SliceConfig slice;
  const std::size_t pixels = grid.pixelCount();
  for (const AveragingSpec& spec : averagingMethodRegistry()) {
    SCOPED_TRACE(spec.name);
    std::vector<double> wSum(pixels, 0.0), wvSum(pixels, 0.0), meanSum(pixels, 0.0), occupied(pixels, 0.0);
    for (const Frame& f : frames) {
      std::vector<double> fw(pixels, 0.0), fwv(pixels, 0.0);
      for (std::size_t i = 0; i < f.radius.size(); ++i) {
        const std::int64_t p = grid.pixelOf(f.position[3 * i], f.position[3 * i + 2]);
        if (p < 0) continue;
        const double y = f.position[3 * i + 1];
        double w = spec.kernel == SliceKernel::tophat ? (std::abs(y) <= 2.5e-3 ? 1.0 : 0.0) : gaussian(y);
        if (spec.weight == ParticleWeight::volume) w *= volume(f.radius[i]);
        fw[p] += w;
        fwv[p] += w * f.velocity[3 * i + 2];
      }
      for (std::size_t p = 0; p < pixels; ++p) {
        wSum[p] += fw[p];
        wvSum[p] += fwv[p];
        if (fw[p] > 0.0) {
          meanSum[p] += fwv[p] / fw[p];
          occupied[p] += 1.0;
        }
      }
    }
    Averager a(grid, slice, {spec.method});
    for (const Frame& f : frames) a.addFrame(f.data());
    const VelocityMap map = a.maps().front();
    EXPECT_EQ(map.method, spec.name);
    std::size_t defined = 0, partlyEmpty = 0;
    for (std::size_t p = 0; p < pixels; ++p) {
      double expected = std::numeric_limits<double>::quiet_NaN();
      switch (spec.normalisation) {
        case Normalisation::particleSum:
          if (wSum[p] > 0.0) expected = wvSum[p] / wSum[p];
          break;
        case Normalisation::voxelMeanOverOccupied:
          if (occupied[p] > 0.0) expected = meanSum[p] / occupied[p];
          break;
        case Normalisation::voxelMeanOverAllFrames:
          if (occupied[p] > 0.0) expected = meanSum[p] / static_cast<double>(frames.size());
          break;
      }
      if (std::isnan(expected)) {
        EXPECT_TRUE(std::isnan(map.velocity_m_s[p])) << "pixel " << p;
        continue;
      }
      ++defined;
      partlyEmpty += occupied[p] > 0.0 && occupied[p] < static_cast<double>(frames.size());
      EXPECT_NEAR(map.velocity_m_s[p], expected, c_tol) << "pixel " << p;
    }
    EXPECT_GT(defined, 1000u);
    EXPECT_GT(partlyEmpty, 100u) << "the frames must leave voxels empty in some frames to tell frame1 from frame2";
  }
}

// Sums over two sets of frames add to the sums over their union (average --merge), where the
// maps of the two sets would not: one voxel, set A holds v = 1 then nothing, set B v = 2, 3 and
// nothing. frame1 = (1 + 2 + 3) / 3 occupied frames (the maps' mean would be (1 + 2.5) / 2),
// frame2 = 6 / 5 frames, the particle methods (one particle per frame at y = 0) 6 / 3.
TEST(AveragingMethods, SumsOfFrameSetsAddToTheSumsOfTheirUnion) {
  const double x = cx(30), z = cz(20);
  auto frame = [&](double vz) { return Frame({{x, 0.0, z, vz, 0.6e-3}}); };
  const Frame empty({{x, 0.0, 0.2, 0.0, 0.6e-3}});  // above the grid: counted outside
  Averager a(MapGrid{}, SliceConfig{}, c_all), b(MapGrid{}, SliceConfig{}, c_all);
  for (const Frame& f : {frame(1.0), empty}) a.addFrame(f.data());
  for (const Frame& f : {frame(2.0), frame(3.0), empty}) b.addFrame(f.data());
  AverageSums sums = a.sums();
  addSums(sums, b.sums());
  EXPECT_EQ(sums.frames, 5u);
  EXPECT_EQ(sums.outsideGrid, 2u);
  const auto maps = mapsFromSums(MapGrid{}, SliceConfig{}, sums);
  const std::size_t p = at(30, 20);
  EXPECT_NEAR(byName(maps, "frame1").velocity_m_s[p], 2.0, c_tol);
  EXPECT_EQ(byName(maps, "frame1").weight[p], 3.0);
  EXPECT_NEAR(byName(maps, "frame2").velocity_m_s[p], 1.2, c_tol);
  for (const char* m : {"particle_tophat", "particle_gaussian", "particle_volume_gaussian"})
    EXPECT_NEAR(byName(maps, m).velocity_m_s[p], 2.0, c_tol) << m;
  EXPECT_NEAR(byName(maps, "particle_tophat").weight[p], 3.0, c_tol);
  EXPECT_NEAR(byName(maps, "particle_tophat").weightedSum[p], 6.0, c_tol);
  // The maps of the union from the sums are those of one averager over all five frames.
  Averager all(MapGrid{}, SliceConfig{}, c_all);
  for (const Frame& f : {frame(1.0), empty, frame(2.0), frame(3.0), empty}) all.addFrame(f.data());
  const auto single = all.maps();
  for (std::size_t k = 0; k < single.size(); ++k) {
    EXPECT_NEAR(maps[k].velocity_m_s[p], single[k].velocity_m_s[p], c_tol) << single[k].method;
    EXPECT_EQ(maps[k].weight[p], single[k].weight[p]) << single[k].method;
  }
}

TEST(AveragingMethods, ParseNamesAndRejectUnknown) {
  EXPECT_EQ(parseAveragingMethods("frame1,particle_gaussian"),
            (std::vector<AveragingMethod>{AveragingMethod::frame1, AveragingMethod::particleGaussian}));
  EXPECT_EQ(parseAveragingMethods("frame2,,frame2"), (std::vector<AveragingMethod>{AveragingMethod::frame2}))
      << "empty items are skipped and duplicates dropped";
  EXPECT_EQ(parseAveragingMethods("frame1,frame2,particle_tophat,particle_gaussian,particle_volume_gaussian"), c_all);
  for (AveragingMethod m : c_all) EXPECT_EQ(parseAveragingMethods(methodName(m)).front(), m);
  try {
    (void)parseAveragingMethods("frame1,mr_type");
    ADD_FAILURE() << "expected an InputError for an unknown method";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("unknown method 'mr_type'"), std::string::npos) << msg;
    for (const char* known : {"frame1", "frame2", "particle_tophat", "particle_gaussian", "particle_volume_gaussian"})
      EXPECT_NE(msg.find(known), std::string::npos) << "expected the known method " << known << " in: " << msg;
  }
  EXPECT_THROW((void)parseAveragingMethods(""), InputError);
}

}  // namespace
}  // namespace fbmr
