// Voidage weights in motion and in use (docs/physics.md 7.4, 5.6; hazards 12, 19, 22): no jumps as a
// particle crosses cell boundaries or the axis, agreement with a sampled sphere, thread
// independence, interpolation and spreading with the same weights.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "common/scene.h"
#include "simulate/fluid/voidage.h"
#include "tests/simulate/fluid/voidage_test_support.h"

namespace fbmr::fluid {
namespace {

using namespace fbmr::fluid::testing;

// Largest change of any cell voidage between successive positions of one particle on a path.
double maxVoidageStep(const CylindricalGrid& g, const std::vector<Point>& path) {
  const double share = c_volume / g.cellVolume_m3();
  std::vector<double> prev(g.cellCount(), 0.0), cur(g.cellCount(), 0.0);
  std::vector<CellWeight> w, wPrev;
  double worst = 0.0;
  for (std::size_t k = 0; k < path.size(); ++k) {
    particleCellWeights(g, path[k].x, path[k].y, path[k].z, c_radius, w);
    for (const CellWeight& e : w) cur[e.cell] = e.weight;
    if (k > 0) {
      for (const CellWeight& e : w) worst = std::max(worst, share * std::fabs(cur[e.cell] - prev[e.cell]));
      for (const CellWeight& e : wPrev) worst = std::max(worst, share * std::fabs(cur[e.cell] - prev[e.cell]));
    }
    for (const CellWeight& e : wPrev) prev[e.cell] = 0.0;
    for (const CellWeight& e : w) prev[e.cell] = cur[e.cell], cur[e.cell] = 0.0;
    wPrev = w;
  }
  return worst;
}

struct Path {
  const char* name;
  std::vector<Point> (*make)(double step);
};

const Path c_paths[] = {
    {"vertical through layer planes",
     [](double h) {
       return line({0.01, 0.002, 0.002}, {0.01, 0.002, 0.012}, h);
     }},
    {"azimuthal through sector planes", [](double h) { return arc(0.011, 0.0, c_pi / 3, 0.012, h); }},
    {"radial through annulus circles to the wall",
     [](double h) {
       return line({0.002, 0.0002, 0.012}, {0.0214, 0.002147, 0.012}, h);
     }},
    {"straight through the axis",
     [](double h) {
       return line({-0.002, 0.0, 0.012}, {0.002, 0.0, 0.012}, h);
     }},
    {"past the axis at 0.2 mm",
     [](double h) {
       return line({-0.002, 0.0002, 0.012}, {0.002, 0.0002, 0.012}, h);
     }},
    {"diagonal across everything",
     [](double h) {
       return line({-0.015, -0.012, 0.001}, {0.012, 0.017, 0.014}, h);
     }},
};

TEST(VoidageContinuity, ACrossingParticleChangesTheVoidageSmoothly) {
  // Hazard 19: centroid binning jumps by V_p / V_c = 0.0119 at every crossing. Here the largest
  // change per 1 um step must be tiny, and halve when the step halves (no jump anywhere).
  const CylindricalGrid g = paperGrid();
  const double jump = c_volume / g.cellVolume_m3();
  EXPECT_NEAR(jump, 0.0119, 0.00005);
  for (const Path& p : c_paths) {
    const double coarse = maxVoidageStep(g, p.make(1e-6)), fine = maxVoidageStep(g, p.make(0.5e-6));
    std::printf("%-44s max |d eps| per 1 um: %.3g, per 0.5 um: %.3g (ratio %.3f)\n", p.name, coarse, fine,
                fine / coarse);
    EXPECT_LT(coarse, 1e-4) << p.name;
    EXPECT_GT(coarse, 0.0) << p.name;
    EXPECT_NEAR(fine / coarse, 0.5, 0.1) << p.name;
  }
}

double maxWeightError(const CylindricalGrid& g, double x, double y, double z) {
  const std::vector<double> ref = sampledWeights(g, {x, y, z}, 40);
  std::vector<double> mine(g.cellCount(), 0.0);
  std::vector<CellWeight> w;
  particleCellWeights(g, x, y, z, c_radius, w);
  for (const CellWeight& e : w) mine[e.cell] = e.weight;
  double worst = 0.0;
  for (std::size_t c = 0; c < ref.size(); ++c) worst = std::max(worst, std::fabs(ref[c] - mine[c]));
  return worst;
}

TEST(VoidageAccuracy, WeightsMatchASampledSphere) {
  // docs/physics.md 7.4: exact for layers and for sectors away from the axis, O(R/r_b) for the
  // annulus circles; corners carry the error of the product form (the volume beyond two planes is
  // not the product of the two fractions); the axis region is an approximation (even split
  // blended in). The lattice reference itself is good to about 1e-3.
  const CylindricalGrid g = paperGrid();
  struct Case {
    const char* name;
    double r, theta, z, tolerance;
  };
  const Case cases[] = {
      {"layer plane", 0.010, 9.0 * c_pi / 180, 0.0053, 0.001},
      {"sector plane, annulus 5", 0.0195, 0.03, 0.012, 0.001},
      {"sector and layer corner", 0.010, 0.3, 0.0053, 0.01},
      {"sector, layer, circle corner", 0.0155, 12.9 * c_pi / 180, 0.0098, 0.01},
      {"annulus circle at 4.4 mm", 0.0046, 0.3, 0.012, 0.02},
      {"annulus circle at 17.6 mm", 0.0174, 0.05, 0.012, 0.01},
      {"wall contact", 0.0214, 0.0, 0.012, 0.01},
      {"0.9 mm from the axis", 0.0009, 0.4, 0.012, 0.01},
      {"0.5 mm from the axis", 0.0005, 0.4, 0.012, 0.04},
      {"0.3 mm from the axis", 0.0003, 0.4, 0.012, 0.04},
      {"0.1 mm from the axis", 0.0001, 1.2, 0.012, 0.04},
  };
  for (const Case& c : cases) {
    const double err = maxWeightError(g, c.r * std::cos(c.theta), c.r * std::sin(c.theta), c.z);
    std::printf("%-28s largest |w - w_sampled| = %.4f\n", c.name, err);
    EXPECT_LT(err, c.tolerance) << c.name;
  }
}

TEST(VoidageField, ResultDoesNotDependOnTheThreadCount) {
  const CylindricalGrid g = paperGrid();
  std::vector<double> store[4];
  const ParticleSpheres spheres = randomSpheres(6000, 5, 0.0006, 0.0406, 0.0214, store);
  const int saved = omp_get_max_threads();
  VoidageField one(g), two(g);
  omp_set_num_threads(1);
  one.update(spheres);
  omp_set_num_threads(2);
  two.update(spheres);
  omp_set_num_threads(saved);
  expectSameField(g, spheres, one, two);
}

TEST(VoidageCoupling, SpreadingConservesForceAndInterpolationKeepsConstants) {
  // Hazard 12: sum_c S_p,c V_c = sum_i F_i to round-off with the voidage weights.
  const CylindricalGrid g = paperGrid();
  std::vector<double> store[4];
  VoidageField field(g);
  field.update(randomSpheres(3000, 9, 0.0, 0.11, 0.0216, store));
  expectSpreadingConserves(g, field, 9);
  // Interpolating the voidage field gives each particle a value inside the cells' range.
  const std::vector<double> eps = field.voidages();
  const VoidageStats s = field.stats();
  for (std::size_t p = 0; p < field.particleCount(); ++p) {
    const double e = field.interpolate(p, eps);
    ASSERT_TRUE(e >= s.minVoidage - 1e-15 && e <= s.maxVoidage + 1e-15);
  }
}

}  // namespace
}  // namespace fbmr::fluid
