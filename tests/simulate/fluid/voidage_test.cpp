// Voidage weights (docs/physics.md 7.4, 5.6; hazards 12, 18, 19, 22): partition of unity at every kind
// of cell boundary, exact solid-volume conservation, continuity as a particle crosses cells,
// agreement with a sampled reference, thread independence, interpolation and spreading.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "common/rng.h"
#include "common/scene.h"
#include "simulate/fluid/voidage.h"
#include "tests/simulate/fluid/voidage_test_support.h"

namespace fbmr::fluid {
namespace {

using namespace fbmr::fluid::testing;

// Particles straddling every kind of boundary of the paper grid (hazard 18).
std::vector<Point> boundaryCases() {
  const double deg = c_pi / 180.0;
  return {
      polar(0.010, 0.3, 0.005),
      polar(0.010, 0.3, 0.0053),  // layer plane
      polar(0.011, 18 * deg, 0.02),
      polar(0.011, 18.5 * deg, 0.02),  // sector plane, annulus 3
      polar(0.0044, 0.3, 0.02),
      polar(0.0090, 2.0, 0.02),       // annulus circles
      polar(0.0175, 10 * deg, 0.01),  // circle + sector + layer
      {0.0, 0.0, 0.02},
      {1e-13, 0.0, 0.02},
      {-0.0, -0.0, 0.02},  // the axis
      polar(0.3e-3, 0.4, 0.02),
      polar(0.6e-3, -2.0, 0.02),
      polar(0.9e-3, 3.1, 0.005),
      polar(0.0214, 1.0, 0.02),
      polar(0.02145, 0.0, 0.02),
      polar(0.0214, 10 * deg, 0.0),  // wall
      polar(0.005, 1.0, 0.6e-3),
      polar(0.005, 1.0, 0.59e-3),
      polar(0.005, 1.0, 0.1147),  // plate, top
  };
}

TEST(VoidageWeights, PartitionOfUnityAtLayerSectorAnnulusAxisAndWall) {
  const CylindricalGrid g = paperGrid();
  std::vector<CellWeight> w;
  for (const Point& p : boundaryCases()) {
    particleCellWeights(g, p.x, p.y, p.z, c_radius, w);
    double sum = 0.0;
    std::map<std::uint32_t, int> seen;
    for (const CellWeight& e : w) {
      EXPECT_GT(e.weight, 0.0);
      EXPECT_LE(e.weight, 1.0);
      EXPECT_LT(e.cell, g.cellCount());
      EXPECT_EQ(++seen[e.cell], 1) << "cell listed twice";
      sum += e.weight;
    }
    EXPECT_NEAR(sum, 1.0, 1e-15) << "at " << p.x << " " << p.y << " " << p.z;
    EXPECT_GE(w.size(), 1u);
    EXPECT_LE(w.size(), 16u);
    // The cell holding the centre gets part of the volume.
    const std::uint32_t home = static_cast<std::uint32_t>(g.flatIndex(g.locateCartesian(p.x, p.y, p.z)));
    EXPECT_TRUE(std::any_of(w.begin(), w.end(), [&](const CellWeight& e) { return e.cell == home; }));
  }
}

std::map<std::uint32_t, double> weightMap(const CylindricalGrid& g, const Point& p) {
  std::vector<CellWeight> w;
  particleCellWeights(g, p.x, p.y, p.z, c_radius, w);
  std::map<std::uint32_t, double> m;
  for (const CellWeight& e : w) m[e.cell] = e.weight;
  return m;
}

TEST(VoidageWeights, SymmetricPositionsSplitExactly) {
  const CylindricalGrid g = paperGrid();
  // Centre on a layer plane: half in each layer.
  auto m = weightMap(g, polar(0.011, 9 * c_pi / 180, 0.010));
  ASSERT_EQ(m.size(), 2u);
  for (const auto& [cell, w] : m) EXPECT_NEAR(w, 0.5, 1e-15);
  // Centre on a sector plane of annulus 3: half in each sector.
  m = weightMap(g, polar(0.011, 18 * c_pi / 180, 0.012));
  ASSERT_EQ(m.size(), 2u);
  for (const auto& [cell, w] : m) EXPECT_NEAR(w, 0.5, 1e-14);
  // On the axis: a quarter in each of the four 90-degree sectors (docs/physics.md 7.4).
  m = weightMap(g, {0.0, 0.0, 0.012});
  ASSERT_EQ(m.size(), 4u);
  for (const auto& [cell, w] : m) EXPECT_NEAR(w, 0.25, 1e-15);
}

std::vector<Point> randomBed(std::size_t n, double radius, double height) {
  std::vector<Point> pts(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double r = (radius - c_radius) * std::sqrt(uniform01(3, RngStream::initialPositionX, k));
    const double theta = 2.0 * c_pi * uniform01(3, RngStream::initialPositionY, k);
    pts[k] = polar(r, theta, c_radius + (height - c_radius) * uniform01(3, RngStream::initialPositionZ, k));
  }
  for (const Point& p : boundaryCases()) pts.push_back(p);
  return pts;
}

struct Arrays {
  std::vector<double> x, y, z, r;
  ParticleSpheres spheres() const { return {x, y, z, r}; }
};
Arrays toArrays(const std::vector<Point>& pts) {
  Arrays a;
  for (const Point& p : pts) a.x.push_back(p.x), a.y.push_back(p.y), a.z.push_back(p.z), a.r.push_back(c_radius);
  return a;
}

TEST(VoidageField, SolidVolumeIsConservedExactly) {
  // Hazard 18: sum_c (1 - eps_c) V_c = N V_p to round-off.
  const CylindricalGrid g = paperGrid();
  const Arrays a = toArrays(randomBed(5000, g.radius_m(), 0.05));
  VoidageField field(g);
  field.update(a.spheres());
  double solid = 0.0, fromVoidage = 0.0;
  for (std::size_t c = 0; c < g.cellCount(); ++c) {
    solid += field.solidVolume_m3()[c];
    fromVoidage += (1.0 - field.voidage(c)) * g.cellVolume_m3();
  }
  const double expected = a.r.size() * c_volume;
  EXPECT_NEAR(solid, expected, 1e-13 * expected);
  EXPECT_NEAR(fromVoidage, expected, 1e-12 * expected);
  for (std::size_t p = 0; p < field.particleCount(); ++p) {
    double sum = 0.0;
    for (const CellWeight& e : field.weights(p)) sum += e.weight;
    ASSERT_NEAR(sum, 1.0, 1e-15) << "particle " << p;
  }
  const VoidageStats s = field.stats();
  EXPECT_LE(s.maxVoidage, 1.0);
  EXPECT_GT(s.minVoidage, 0.5);  // 5000 particles spread over 0.05 m: no cell is packed
}

TEST(VoidageField, VolumeBeyondTheWallIsCountedAndKeptInTheWallCell) {
  const CylindricalGrid g = paperGrid();
  const Arrays a = toArrays({polar(0.0215, 0.2, 0.02), polar(0.01, 0.2, 0.02)});  // 0.1 mm past the wall
  VoidageField field(g);
  field.update(a.spheres());
  const VoidageStats s = field.stats();
  EXPECT_EQ(s.particlesOutsideGrid, 1u);
  const double u = (0.022 - 0.0215) / c_radius;  // cap beyond a plane at s = 0.5 mm
  const double cap = 1.0 - 0.25 * (1 + u) * (1 + u) * (2 - u);
  EXPECT_NEAR(s.volumeOutsideGrid_m3, cap * c_volume, 1e-12 * c_volume);
  double solid = 0.0;
  for (double v : field.solidVolume_m3()) solid += v;
  EXPECT_NEAR(solid, 2.0 * c_volume, 1e-13 * c_volume);
}

TEST(VoidageField, RepeatedUpdatesGiveTheWeightsOfAFreshFieldWhateverTheParticlesDid) {
  // update() reuses the weight of a sphere that stays well inside the cell it was wholly in (a cache
  // per row that checks position and radius). Moving spheres (some across boundaries, some barely),
  // rows reordered, radii changed, particles removed: every update must give the bits of a field
  // that computes everything afresh, outside fractions included.
  const CylindricalGrid g = paperGrid();
  std::vector<double> store[4];
  const ParticleSpheres start = randomSpheres(6000, 11, 0.0, 0.1150, 0.0216, store);
  std::vector<double> x(start.x_m.begin(), start.x_m.end()), y(start.y_m.begin(), start.y_m.end()),
      z(start.z_m.begin(), start.z_m.end()), r(start.radius_m.begin(), start.radius_m.end());
  VoidageField cached(g);
  std::size_t wholeFirst = 0;
  for (int round = 0; round < 8; ++round) {
    if (round > 0) {
      const double step = round % 2 ? 2e-6 : 4e-4;  // much less than the typical slack, and more
      for (std::size_t p = 0; p < x.size(); ++p) {
        x[p] += step * (uniform01(round, RngStream::initialPositionX, p) - 0.5);
        y[p] += step * (uniform01(round, RngStream::initialPositionY, p) - 0.5);
        z[p] += step * (uniform01(round, RngStream::initialPositionZ, p) - 0.5);
      }
    }
    if (round == 3)
      for (auto* v : {&x, &y, &z, &r}) std::reverse(v->begin(), v->end());
    if (round == 5)
      for (std::size_t p = 0; p < r.size(); p += 7) r[p] *= 1.01;
    if (round == 6)
      for (auto* v : {&x, &y, &z, &r}) v->resize(v->size() - 1000);
    const ParticleSpheres spheres{x, y, z, r};
    cached.update(spheres);
    VoidageField fresh(g);
    fresh.update(spheres);
    expectSameField(g, spheres, cached, fresh);
    const VoidageStats a = cached.stats(), b = fresh.stats();
    EXPECT_EQ(a.particlesOutsideGrid, b.particlesOutsideGrid);
    EXPECT_EQ(a.volumeOutsideGrid_m3, b.volumeOutsideGrid_m3);
    if (round == 0)
      for (std::size_t p = 0; p < spheres.size(); ++p) wholeFirst += cached.weights(p).size() == 1;
  }
  EXPECT_GT(wholeFirst, 1000u);  // the cache has something to do
}

}  // namespace
}  // namespace fbmr::fluid
