// The voidage-grid method (docs/physics.md 7.1, 7.4 method 3; simulate/fluid/voidage_grid.h): the exact
// fine -> fluid overlap table, partition of unity at fine and fluid boundaries, solid-volume
// conservation, continuity against a derived bound, agreement with a sampled sphere (both methods,
// printed), scene options and their errors, thread independence, and update() timings (printed only).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

#include "common/errors.h"
#include "common/rng.h"
#include "common/scene.h"
#include "simulate/fluid/voidage.h"
#include "simulate/fluid/voidage_grid.h"
#include "tests/simulate/fluid/voidage_test_support.h"

namespace fbmr::fluid {
namespace {

using namespace fbmr::fluid::testing;

VoidageOptions gridOptions(double radial_m = 2.2e-3, double axial_m = 4e-3) {
  VoidageOptions o;
  o.method = VoidageMethod::voidageGrid;
  o.voidageGridRadial_m = radial_m;
  o.voidageGridAxial_m = axial_m;
  return o;
}

// ---------------------------------------------------------------------------------------------
// The overlap table.

struct GridCase {
  const char* name;
  double radial_m, axial_m;
};
// The paper's voidage grid; one coarser than the fluid annuli with thin unaligned layers; one with
// the fluid layers (nested axially, unaligned radially).
const GridCase c_gridCases[] = {
    {"2.2 mm x 4 mm (paper)", 2.2e-3, 4e-3},
    {"R/3 x 3 mm", 0.022 / 3, 3e-3},
    {"R/7 x 5 mm", 0.022 / 7, 5e-3},
};

TEST(VoidageGridTable, PaperVoidageGridHasTenAnnuliAndALayerStickingOut) {
  const CylindricalGrid g = paperGrid();
  const VoidageGrid vg(g, 2.2e-3, 4e-3);
  EXPECT_EQ(vg.fineGrid().annuli(), 10);
  EXPECT_DOUBLE_EQ(vg.fineGrid().annulusWidth_m(), 2.2e-3);
  EXPECT_EQ(vg.fineGrid().layers(), 29);  // 116 mm against the fluid grid's 115 mm
  EXPECT_EQ(vg.fineCellCount(), 400u * 29u);
  EXPECT_EQ(vg.fluidCellCount(), g.cellCount());
  std::printf("paper voidage grid: %zu fine cells, %zu overlaps (%.2f per fine cell)\n", vg.fineCellCount(),
              vg.overlapCount(), static_cast<double>(vg.overlapCount()) / vg.fineCellCount());
  // A fine layer height that divides the fluid height within 1e-6 adds no extra layer.
  EXPECT_EQ(VoidageGrid(g, 2.2e-3, 0.115 / 23 * (1 + 1e-9)).fineGrid().layers(), 23);
}

TEST(VoidageGridTable, RowsSumToTheInDomainVolumeAndColumnsToTheFluidCellVolume) {
  const CylindricalGrid g = paperGrid();
  for (const GridCase& gc : c_gridCases) {
    const VoidageGrid vg(g, gc.radial_m, gc.axial_m);
    const CylindricalGrid& fine = vg.fineGrid();
    std::vector<double> columns(g.cellCount(), 0.0);
    double total = 0.0;
    for (std::size_t f = 0; f < vg.fineCellCount(); ++f) {
      const CellBounds b = fine.bounds(fine.cellIndex(f));
      const double rOuter = std::min(b.rOuter_m, g.radius_m()), zTop = std::min(b.zTop_m, g.height_m());
      const double inDomain = 0.5 * (b.thetaEnd_rad - b.thetaBegin_rad) * (rOuter * rOuter - b.rInner_m * b.rInner_m) *
                              (zTop - b.zBottom_m);
      double rowVolume = 0.0, rowFraction = 0.0;
      std::uint32_t previous = 0;
      bool first = true;
      for (const FineCellOverlap& o : vg.overlaps(f)) {
        ASSERT_LT(o.fluidCell, g.cellCount());
        ASSERT_TRUE(first || o.fluidCell > previous) << "row " << f << " not in increasing cell order";
        ASSERT_GT(o.volume_m3, 0.0);
        ASSERT_GT(o.fraction, 0.0);
        ASSERT_LE(o.fraction, 1.0);
        // The overlap lies in the fluid cell's own bounds.
        const CellBounds c = g.bounds(g.cellIndex(o.fluidCell));
        ASSERT_TRUE(c.zTop_m > b.zBottom_m && c.zBottom_m < b.zTop_m && c.rOuter_m > b.rInner_m &&
                    c.rInner_m < b.rOuter_m && c.thetaEnd_rad > b.thetaBegin_rad && c.thetaBegin_rad < b.thetaEnd_rad)
            << gc.name << ": fine cell " << f << " listed with fluid cell " << o.fluidCell << " it does not touch";
        rowVolume += o.volume_m3;
        rowFraction += o.fraction;
        columns[o.fluidCell] += o.volume_m3;
        previous = o.fluidCell;
        first = false;
      }
      ASSERT_NEAR(rowVolume, inDomain, 1e-12 * inDomain) << gc.name << ": fine cell " << f;
      ASSERT_NEAR(vg.inDomainVolume_m3(f), inDomain, 1e-12 * inDomain) << gc.name << ": fine cell " << f;
      ASSERT_NEAR(rowFraction, 1.0, 1e-14) << gc.name << ": fine cell " << f;
      total += rowVolume;
    }
    const double vc = g.cellVolume_m3();
    for (std::size_t c = 0; c < g.cellCount(); ++c)
      ASSERT_NEAR(columns[c], vc, 1e-12 * vc) << gc.name << ": fluid cell " << c;
    const double domain = c_pi * g.radius_m() * g.radius_m() * g.height_m();
    EXPECT_NEAR(total, domain, 1e-12 * domain) << gc.name;
  }
}

TEST(VoidageGridTable, CoincidentPlanesGiveNoSlivers) {
  // Fine annuli 2a, 2a + 1 lie in fluid annulus a; at z = 20 mm the fine and fluid planes coincide.
  const CylindricalGrid g = paperGrid();
  const VoidageGrid vg(g, 2.2e-3, 4e-3);
  const CylindricalGrid& fine = vg.fineGrid();
  for (std::size_t f = 0; f < vg.fineCellCount(); ++f) {
    const CellIndex fi = fine.cellIndex(f);
    for (const FineCellOverlap& o : vg.overlaps(f)) {
      const CellIndex ci = g.cellIndex(o.fluidCell);
      ASSERT_EQ(ci.annulus, fi.annulus / 2);
      if (fi.layer == 4) {
        ASSERT_EQ(ci.layer, 3);
      }  // [16, 20) mm lies in [15, 20) mm
      if (fi.layer == 5) {
        ASSERT_EQ(ci.layer, 4);
      }  // [20, 24) mm lies in [20, 25) mm
    }
    // Fine annulus 0 is fluid annulus 0's inner half with the same four sectors.
    if (fi.annulus == 0 && fi.layer == 5) {
      ASSERT_EQ(vg.overlaps(f).size(), 1u);
      EXPECT_EQ(g.cellIndex(vg.overlaps(f)[0].fluidCell).sector, fi.sector);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Particle weights.

// Particles straddling the fine and the fluid boundaries of the paper grids.
std::vector<Point> boundaryCases() {
  const double deg = c_pi / 180.0;
  return {
      polar(0.010, 0.3, 0.004),
      polar(0.010, 0.3, 0.0043),  // fine layer plane
      polar(0.010, 0.3, 0.005),
      polar(0.010, 0.3, 0.0053),  // fluid layer plane
      polar(0.010, 0.3, 0.020),
      polar(0.010, 0.3, 0.0197),  // both
      polar(0.011, 18 * deg, 0.013),
      polar(0.011, 18.5 * deg, 0.013),  // fluid sector plane, annulus 3
      polar(0.0121, 360.0 / 44 * deg, 0.013),
      polar(0.0121, 360.0 / 44 * deg + 0.03, 0.013),  // fine sector, fine annulus 5
      polar(0.0066, 0.0, 0.013),
      polar(0.0066, 2 * c_pi - 1e-9, 0.013),  // theta = 0 in annulus 1
      polar(0.0022, 0.3, 0.013),
      polar(0.0024, 2.0, 0.013),  // fine annulus circle
      polar(0.0044, 0.3, 0.013),
      polar(0.0090, 2.0, 0.013),        // fluid annulus circles
      polar(0.0175, 10 * deg, 0.0098),  // circle + sector + layer
      {0.0, 0.0, 0.013},
      {1e-13, 0.0, 0.013},
      {-0.0, -0.0, 0.013},  // the axis
      polar(0.3e-3, 0.4, 0.013),
      polar(0.6e-3, -2.0, 0.013),
      polar(0.9e-3, 3.1, 0.005),
      polar(0.0214, 1.0, 0.013),
      polar(0.02145, 0.0, 0.013),
      polar(0.0214, 10 * deg, 0.0),  // wall
      polar(0.005, 1.0, 0.6e-3),
      polar(0.005, 1.0, 0.59e-3),  // plate
      polar(0.005, 1.0, 0.1147),
      polar(0.005, 1.0, 0.1149),
      polar(0.0214, 0.2, 0.1152),  // top (fine layer sticks out)
  };
}

TEST(VoidageGridWeights, PartitionOfUnityAtFineAndFluidBoundariesAxisAndWall) {
  const CylindricalGrid g = paperGrid();
  for (const GridCase& gc : c_gridCases) {
    const VoidageGrid vg(g, gc.radial_m, gc.axial_m);
    std::vector<CellWeight> w;
    for (const Point& p : boundaryCases()) {
      const double outside = vg.fluidCellWeights(p.x, p.y, p.z, c_radius, w);
      EXPECT_GE(outside, 0.0);
      EXPECT_LE(outside, 1.0);
      double sum = 0.0;
      for (std::size_t k = 0; k < w.size(); ++k) {
        EXPECT_GT(w[k].weight, 0.0);
        EXPECT_LE(w[k].weight, 1.0);
        EXPECT_LT(w[k].cell, g.cellCount());
        if (k > 0) {
          EXPECT_GT(w[k].cell, w[k - 1].cell) << "cell listed twice or out of order";
        }
        sum += w[k].weight;
      }
      EXPECT_NEAR(sum, 1.0, 1e-15) << gc.name << " at " << p.x << " " << p.y << " " << p.z;
      const std::uint32_t home = static_cast<std::uint32_t>(g.flatIndex(g.locateCartesian(p.x, p.y, p.z)));
      EXPECT_TRUE(std::any_of(w.begin(), w.end(), [&](const CellWeight& e) { return e.cell == home; }))
          << gc.name << " at " << p.x << " " << p.y << " " << p.z;
    }
  }
}

TEST(VoidageGridWeights, OutsideFractionIsMeasuredAgainstTheFluidDomain) {
  // The fine grid reaches 116 mm; a particle at the 115 mm top still has its cap above counted.
  const CylindricalGrid g = paperGrid();
  const VoidageGrid vg(g, 2.2e-3, 4e-3);
  std::vector<CellWeight> w, analytic;
  const Point p = polar(0.005, 1.0, 0.1149);
  EXPECT_EQ(vg.fluidCellWeights(p.x, p.y, p.z, c_radius, w), particleCellWeights(g, p.x, p.y, p.z, c_radius, analytic));
  EXPECT_GT(vg.fluidCellWeights(p.x, p.y, p.z, c_radius, w), 0.3);
  // It all goes into the top layer.
  for (const CellWeight& e : w) EXPECT_EQ(g.cellIndex(e.cell).layer, 22);
}

TEST(VoidageGridField, SolidVolumeIsConserved) {
  const CylindricalGrid g = paperGrid();
  std::vector<double> store[4];
  const ParticleSpheres spheres = randomSpheres(30250, 11, 0.0, 0.115, 0.0216, store);
  for (const GridCase& gc : c_gridCases) {
    VoidageField field(g, gridOptions(gc.radial_m, gc.axial_m));
    ASSERT_EQ(field.method(), VoidageMethod::voidageGrid);
    field.update(spheres);
    const std::vector<double> eps = field.voidages();
    double solid = 0.0;
    for (double e : eps) solid += (1.0 - e) * g.cellVolume_m3();
    const double expected = static_cast<double>(spheres.size()) * c_volume;
    EXPECT_NEAR(solid, expected, 1e-12 * expected) << gc.name;
    const VoidageStats s = field.stats();
    EXPECT_GT(s.particlesOutsideGrid, 0u);
    std::printf("%-24s sum (1 - eps_c) V_c / (N V_p) - 1 = %.2e; eps in [%.4f, %.4f]; %zu particles outside\n", gc.name,
                solid / expected - 1.0, s.minVoidage, s.maxVoidage, s.particlesOutsideGrid);
  }
}

TEST(VoidageGridField, AnalyticOptionIsTheAnalyticSplit) {
  const CylindricalGrid g = paperGrid();
  std::vector<double> store[4];
  const ParticleSpheres spheres = randomSpheres(3000, 13, -0.0003, 0.1153, 0.0218, store);
  VoidageField field(g, VoidageOptions{});
  EXPECT_EQ(field.method(), VoidageMethod::analytic);
  EXPECT_EQ(field.voidageGrid(), nullptr);
  field.update(spheres);
  std::vector<CellWeight> w;
  for (std::size_t p = 0; p < spheres.size(); ++p) {
    particleCellWeights(g, spheres.x_m[p], spheres.y_m[p], spheres.z_m[p], c_radius, w);
    const auto mine = field.weights(p);
    ASSERT_EQ(mine.size(), w.size());
    for (std::size_t k = 0; k < w.size(); ++k) ASSERT_TRUE(mine[k].cell == w[k].cell && mine[k].weight == w[k].weight);
  }
}

TEST(VoidageGridField, ResultDoesNotDependOnTheThreadCount) {
  const CylindricalGrid g = paperGrid();
  std::vector<double> store[4];
  const ParticleSpheres spheres = randomSpheres(6000, 5, 0.0006, 0.0406, 0.0214, store);
  const int saved = omp_get_max_threads();
  VoidageField one(g, gridOptions()), two(g, gridOptions());
  omp_set_num_threads(1);
  one.update(spheres);
  omp_set_num_threads(2);
  two.update(spheres);
  omp_set_num_threads(saved);
  expectSameField(g, spheres, one, two);
  // A copy shares the table and gives the same field.
  VoidageField copy = one;
  copy.update(spheres);
  for (std::size_t c = 0; c < g.cellCount(); ++c) ASSERT_EQ(one.solidVolume_m3()[c], copy.solidVolume_m3()[c]);
}

TEST(VoidageGridField, SpreadingConservesForce) {
  const CylindricalGrid g = paperGrid();
  std::vector<double> store[4];
  const ParticleSpheres spheres = randomSpheres(3000, 9, 0.0, 0.11, 0.0216, store);
  VoidageField field(g, gridOptions());
  field.update(spheres);
  expectSpreadingConserves(g, field, 9);
}

// ---------------------------------------------------------------------------------------------
// Continuity.

struct Path {
  const char* name;
  bool nearAxis;  // passes within R_p of the axis
  std::vector<Point> (*make)(double step);
};

const Path c_paths[] = {
    {"vertical through fine and fluid layers", false,
     [](double h) {
       return line({0.01, 0.002, 0.002}, {0.01, 0.002, 0.022}, h);
     }},
    {"azimuthal through sector planes", false, [](double h) { return arc(0.011, 0.0, c_pi / 3, 0.012, h); }},
    {"azimuthal in fine annulus 1", false, [](double h) { return arc(0.0030, 0.0, c_pi, 0.013, h); }},
    {"radial through circles to the wall", false,
     [](double h) {
       return line({0.0012, 0.0002, 0.012}, {0.0214, 0.002147, 0.012}, h);
     }},
    {"through the top", false,
     [](double h) {
       return line({0.005, 0.001, 0.112}, {0.006, 0.001, 0.1153}, h);
     }},
    {"straight through the axis", true,
     [](double h) {
       return line({-0.002, 0.0, 0.012}, {0.002, 0.0, 0.012}, h);
     }},
    {"past the axis at 0.2 mm", true,
     [](double h) {
       return line({-0.002, 0.0002, 0.012}, {0.002, 0.0002, 0.012}, h);
     }},
    {"diagonal across everything", false,
     [](double h) {
       return line({-0.015, -0.012, 0.001}, {0.012, 0.017, 0.024}, h);
     }},
};

// max_c |after_c - before_c| and sum_c |after_c - before_c| of two sparse weight lists; `scratch`
// (one entry per cell) is all zero before and after.
struct Change {
  double maxAbs = 0.0, sumAbs = 0.0;
};
Change change(const std::vector<CellWeight>& before, const std::vector<CellWeight>& after,
              std::vector<double>& scratch) {
  for (const CellWeight& e : before) scratch[e.cell] -= e.weight;
  for (const CellWeight& e : after) scratch[e.cell] += e.weight;
  Change c;
  for (const auto* list : {&before, &after})
    for (const CellWeight& e : *list) {  // a cell in both lists is read once, then zero
      c.maxAbs = std::max(c.maxAbs, std::fabs(scratch[e.cell]));
      c.sumAbs += std::fabs(scratch[e.cell]);
      scratch[e.cell] = 0.0;
    }
  return c;
}

struct StepResult {
  double maxVoidageStep = 0.0;     // largest |d eps_c| over the path
  double worstBoundExcess = -1.0;  // max over steps of max_c |d w_c| - (1/2) sum_f |d w_f| (<= round-off)
};

StepResult walk(const VoidageGrid& vg, const CylindricalGrid& g, const std::vector<Point>& path) {
  const double share = c_volume / g.cellVolume_m3();
  std::vector<double> fluidScratch(g.cellCount(), 0.0), fineScratch(vg.fineCellCount(), 0.0);
  std::vector<CellWeight> fluidPrev, fluidCur, finePrev, fineCur;
  StepResult r;
  for (std::size_t k = 0; k < path.size(); ++k) {
    vg.fluidCellWeights(path[k].x, path[k].y, path[k].z, c_radius, fluidCur);
    particleCellWeights(vg.fineGrid(), path[k].x, path[k].y, path[k].z, c_radius, fineCur);
    if (k > 0) {
      const Change fluid = change(fluidPrev, fluidCur, fluidScratch), fine = change(finePrev, fineCur, fineScratch);
      r.maxVoidageStep = std::max(r.maxVoidageStep, share * fluid.maxAbs);
      r.worstBoundExcess = std::max(r.worstBoundExcess, fluid.maxAbs - 0.5 * fine.sumAbs);
    }
    std::swap(fluidPrev, fluidCur);
    std::swap(finePrev, fineCur);
  }
  return r;
}

TEST(VoidageGridContinuity, ACrossingParticleChangesTheVoidageWithinTheDerivedBound) {
  // voidage_grid.h: |d w_c| <= (1/2) sum_f |d w_f| (row-stochastic table), and the fine cap split
  // moves at most (3 d / (4 R_p)) K of the volume, K = 2 + 2 sqrt 2 away from the axis and
  // K = 2 + 8/3 + 2 sqrt(1 + pi^2/4) within R_p of it. Per 1 um on the paper grid:
  const CylindricalGrid g = paperGrid();
  const VoidageGrid vg(g, 2.2e-3, 4e-3);
  const double share = c_volume / g.cellVolume_m3(), perPlane = 3.0 * 1e-6 / (4.0 * c_radius);
  const double offAxisBound = share * perPlane * (2.0 + 2.0 * std::sqrt(2.0));
  const double axisBound = share * perPlane * (2.0 + 8.0 / 3.0 + 2.0 * std::sqrt(1.0 + c_pi * c_pi / 4.0));
  EXPECT_NEAR(offAxisBound, 7.18e-5, 0.01e-5);
  EXPECT_NEAR(axisBound, 1.248e-4, 0.001e-4);
  std::printf("bound per 1 um: %.3g away from the axis, %.3g near it (centroid binning jumps %.4f)\n", offAxisBound,
              axisBound, share);
  for (const Path& p : c_paths) {
    const StepResult coarse = walk(vg, g, p.make(1e-6)), fine = walk(vg, g, p.make(0.5e-6));
    std::printf("%-40s max |d eps| per 1 um: %.3g, per 0.5 um: %.3g (ratio %.3f)\n", p.name, coarse.maxVoidageStep,
                fine.maxVoidageStep, fine.maxVoidageStep / coarse.maxVoidageStep);
    EXPECT_LE(coarse.worstBoundExcess, 1e-15) << p.name;
    EXPECT_LE(coarse.maxVoidageStep, p.nearAxis ? axisBound : offAxisBound) << p.name;
    EXPECT_GT(coarse.maxVoidageStep, 0.0) << p.name;
    EXPECT_NEAR(fine.maxVoidageStep / coarse.maxVoidageStep, 0.5, 0.1) << p.name;
  }
}

// ---------------------------------------------------------------------------------------------
// Accuracy against a sampled sphere.

// Fraction of the particle volume in the wrong cell: (1/2) sum_c |w_c - w_c,sampled|.
double misplaced(const std::vector<double>& reference, const std::vector<CellWeight>& w) {
  std::vector<double> mine(reference.size(), 0.0);
  for (const CellWeight& e : w) mine[e.cell] = e.weight;
  double sum = 0.0;
  for (std::size_t c = 0; c < reference.size(); ++c) sum += std::fabs(reference[c] - mine[c]);
  return 0.5 * sum;
}

TEST(VoidageGridAccuracy, MisplacedVolumeAgainstASampledSphereForBothMethods) {
  // The lattice reference (n = 30, 113,000 points) is itself good to about 1e-3. The voidage grid
  // spreads the volume of each fine cell over the fluid cells it overlaps, wherever in the fine cell
  // the particle sits, so it misplaces much more than the analytic split (voidage_grid.h).
  const CylindricalGrid g = paperGrid();
  const VoidageGrid vg(g, 2.2e-3, 4e-3);
  std::vector<CellWeight> a, v;
  struct Case {
    const char* name;
    Point p;
  };
  const double deg = c_pi / 180;
  const Case cases[] = {
      {"layer plane", polar(0.010, 9.0 * deg, 0.0053)},
      {"inside one fluid cell", polar(0.0066, 15.0 * deg, 0.0075)},
      {"sector plane, annulus 5", polar(0.0195, 0.03, 0.012)},
      {"sector and layer corner", polar(0.010, 0.3, 0.0053)},
      {"sector, layer, circle corner", polar(0.0155, 12.9 * deg, 0.0098)},
      {"annulus circle at 4.4 mm", polar(0.0046, 0.3, 0.012)},
      {"wall contact", polar(0.0214, 0.0, 0.012)},
      {"0.3 mm from the axis", polar(0.0003, 0.4, 0.012)},
  };
  std::printf("%-30s %10s %14s   (misplaced fraction of V_p)\n", "", "analytic", "voidage grid");
  for (const Case& c : cases) {
    const std::vector<double> ref = sampledWeights(g, c.p, 30);
    particleCellWeights(g, c.p.x, c.p.y, c.p.z, c_radius, a);
    vg.fluidCellWeights(c.p.x, c.p.y, c.p.z, c_radius, v);
    std::printf("%-30s %10.4f %14.4f\n", c.name, misplaced(ref, a), misplaced(ref, v));
  }
  double sumA = 0.0, sumV = 0.0, worstA = 0.0, worstV = 0.0;
  constexpr int c_samples = 60;
  for (std::uint64_t k = 0; k < c_samples; ++k) {
    const Point p = polar(0.0214 * std::sqrt(uniform01(21, RngStream::initialPositionX, k)),
                          2 * c_pi * uniform01(21, RngStream::initialPositionY, k),
                          0.0006 + 0.03 * uniform01(21, RngStream::initialPositionZ, k));
    const std::vector<double> ref = sampledWeights(g, p, 30);
    particleCellWeights(g, p.x, p.y, p.z, c_radius, a);
    vg.fluidCellWeights(p.x, p.y, p.z, c_radius, v);
    const double ea = misplaced(ref, a), ev = misplaced(ref, v);
    sumA += ea, sumV += ev, worstA = std::max(worstA, ea), worstV = std::max(worstV, ev);
  }
  std::printf("%-30s %10.4f %14.4f\n%-30s %10.4f %14.4f\n", "mean of 60 random positions", sumA / c_samples,
              sumV / c_samples, "worst of 60 random positions", worstA, worstV);
  EXPECT_LT(sumA / c_samples, 0.01);
  EXPECT_LT(worstA, 0.05);
  EXPECT_LT(sumV / c_samples, 0.35);
  EXPECT_LT(worstV, 0.8);
  // Smearing, not misplacement of the bulk: a particle well inside one fluid cell keeps most of it.
  const Point inside = polar(0.0066, 15.0 * deg, 0.0075);
  vg.fluidCellWeights(inside.x, inside.y, inside.z, c_radius, v);
  const std::uint32_t home = static_cast<std::uint32_t>(g.flatIndex(g.locateCartesian(inside.x, inside.y, inside.z)));
  for (const CellWeight& e : v)
    if (e.cell == home) {
      EXPECT_GT(e.weight, 0.5);
    }
}

// ---------------------------------------------------------------------------------------------
// Options from a scene and their errors.

TEST(VoidageOptions, FromSceneReadsTheThreeKeys) {
  const VoidageOptions d = VoidageOptions::fromScene(Scene::fromString("[fluid]\n", "d.toml"));
  EXPECT_EQ(d.method, VoidageMethod::analytic);
  EXPECT_EQ(d.voidageGridRadial_m, 2.2e-3);
  EXPECT_EQ(d.voidageGridAxial_m, 4e-3);
  const Scene s = Scene::fromString(
      "[fluid]\nvoidage_method = \"voidage_grid\"\nvoidage_grid_radial_m = 1.1e-3\nvoidage_grid_axial_m = 2.5e-3\n",
      "s.toml");
  const VoidageOptions o = VoidageOptions::fromScene(s);
  EXPECT_EQ(o.method, VoidageMethod::voidageGrid);
  EXPECT_EQ(o.voidageGridRadial_m, 1.1e-3);
  EXPECT_EQ(o.voidageGridAxial_m, 2.5e-3);
  const CylindricalGrid g = CylindricalGrid::fromScene(s);
  const VoidageField field(g, o);
  ASSERT_NE(field.voidageGrid(), nullptr);
  EXPECT_EQ(field.voidageGrid()->fineGrid().annuli(), 20);
  EXPECT_EQ(field.voidageGrid()->fineGrid().layers(), 46);
}

std::string errorOf(const std::string& toml) {
  const Scene s = Scene::fromString(toml, "bad.toml");
  const CylindricalGrid g = CylindricalGrid::fromScene(s);
  try {
    VoidageField field(g, VoidageOptions::fromScene(s));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(VoidageOptions, ARadialSizeThatDoesNotDivideTheRadiusIsOneClearInputError) {
  const std::string msg = errorOf("[fluid]\nvoidage_method = \"voidage_grid\"\nvoidage_grid_radial_m = 3e-3\n");
  std::printf("%s\n", msg.c_str());
  ASSERT_FALSE(msg.empty());
  EXPECT_NE(msg.find("bad.toml: fluid.voidage_grid_radial_m = 0.003 m"), std::string::npos) << msg;
  EXPECT_NE(msg.find("0.022"), std::string::npos) << msg;
  EXPECT_NE(msg.find("7.33333"), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  // Within 1e-6 of an integer is accepted (a typed-in R / 15), beyond it is not.
  EXPECT_EQ(errorOf("[fluid]\nvoidage_method = \"voidage_grid\"\nvoidage_grid_radial_m = 1.4666667e-3\n"), "");
  EXPECT_NE(errorOf("[fluid]\nvoidage_method = \"voidage_grid\"\nvoidage_grid_radial_m = 1.46667e-3\n"), "");
  // Wider than the radius: R / w rounds to 0.
  EXPECT_NE(errorOf("[fluid]\nvoidage_method = \"voidage_grid\"\nvoidage_grid_radial_m = 0.05\n")
                .find("fluid.voidage_grid_radial_m"),
            std::string::npos);
  // Too fine a grid names both keys.
  const std::string big = errorOf("[fluid]\nvoidage_method = \"voidage_grid\"\nvoidage_grid_radial_m = 1e-4\n");
  EXPECT_NE(big.find("fluid.voidage_grid_radial_m"), std::string::npos) << big;
  EXPECT_NE(big.find("fluid.voidage_grid_axial_m"), std::string::npos) << big;
  // The analytic method does not use the keys.
  EXPECT_EQ(errorOf("[fluid]\nvoidage_grid_radial_m = 3e-3\n"), "");
  // Without a scene the message has no file prefix.
  try {
    VoidageGrid(paperGrid(), 3e-3, 4e-3);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("fluid.voidage_grid_radial_m = 0.003 m", 0), 0u) << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// Cost (printed, never a pass/fail criterion).

double threadCpuTime_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct UpdateTime {
  double wall_s = 1e30, cpu_s = 1e30;  // best of the repetitions; cpu: the calling thread's
};

UpdateTime bestUpdateTime(VoidageField& field, const ParticleSpheres& spheres, int threads) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  UpdateTime best;
  for (int rep = 0; rep < 9; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = threadCpuTime_s();
    field.update(spheres);
    best.cpu_s = std::min(best.cpu_s, threadCpuTime_s() - c0);
    best.wall_s = std::min(best.wall_s, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  omp_set_num_threads(saved);
  return best;
}

TEST(VoidageGridCost, UpdateTimeInThePaperBed) {
  // 30,250 particles, r < 21.4 mm, 0.6 mm < z < 30 mm (the packed bed's extent; overlaps do not
  // matter for the cost).
  const CylindricalGrid g = paperGrid();
  std::vector<double> store[4];
  const ParticleSpheres spheres = randomSpheres(30250, 17, 0.0006, 0.03, 0.0214, store);
  const auto t0 = std::chrono::steady_clock::now();
  VoidageField analytic(g), grid(g, gridOptions());
  const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const UpdateTime a1 = bestUpdateTime(analytic, spheres, 1), v1 = bestUpdateTime(grid, spheres, 1);
  const UpdateTime a2 = bestUpdateTime(analytic, spheres, 2), v2 = bestUpdateTime(grid, spheres, 2);
  // On one thread the thread's CPU time does not count time lost to other jobs on a shared machine.
  std::printf(
      "update() of 30,250 particles, best of 9: 1 thread: analytic %.2f ms (CPU %.2f ms), voidage grid "
      "%.2f ms (CPU %.2f ms, %.2fx); 2 threads: analytic %.2f ms, voidage grid %.2f ms (%.2fx); "
      "table built in %.2f ms\n",
      1e3 * a1.wall_s, 1e3 * a1.cpu_s, 1e3 * v1.wall_s, 1e3 * v1.cpu_s, v1.cpu_s / a1.cpu_s, 1e3 * a2.wall_s,
      1e3 * v2.wall_s, v2.wall_s / a2.wall_s, 1e3 * build_s);
  std::size_t entriesA = 0, entriesV = 0;
  for (std::size_t p = 0; p < spheres.size(); ++p)
    entriesA += analytic.weights(p).size(), entriesV += grid.weights(p).size();
  std::printf("fluid cells per particle: analytic %.2f, voidage grid %.2f\n",
              static_cast<double>(entriesA) / spheres.size(), static_cast<double>(entriesV) / spheres.size());
  // The two fields hold the same solid volume; how far apart the voidages are in the packed bed.
  double worst = 0.0, sq = 0.0, bulkWorst = 0.0;
  int worstLayer = 0;
  for (std::size_t c = 0; c < g.cellCount(); ++c) {
    const double d = std::fabs(analytic.voidage(c) - grid.voidage(c));
    const int layer = g.cellIndex(c).layer;
    if (d > worst) worst = d, worstLayer = layer;
    if (layer >= 1 && layer <= 4) bulkWorst = std::max(bulkWorst, d);
    sq += d * d;
  }
  std::printf(
      "voidage grid - analytic over the %zu cells: rms %.4f, max |d eps| %.4f (layer %d), "
      "%.4f in layers 1-4 (5-25 mm, inside the bed)\n",
      g.cellCount(), std::sqrt(sq / g.cellCount()), worst, worstLayer, bulkWorst);
}

}  // namespace
}  // namespace fbmr::fluid
