// The walls' forces on the particles (DemSystem::lastForceTotals, docs/physics.md 3) against closed
// forms: a sphere resting on the plate is held by m g; a settled bed at rest by its weight
// N m g, shared by the plate and the cylinder wall; and the totals are the same bits on one and two
// threads.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>

#include "common/rng.h"
#include "simulate/dem/packing.h"
#include "tests/simulate/dem/dem_test_support.h"

namespace fbmr::dem {
namespace {

constexpr double r = 0.6e-3, g = 9.81, density = 900.0;
const double c_mass_kg = density * 4.0 / 3.0 * M_PI * r * r * r;

// The forces of `steps` steps summed (N x steps) and the step count, for means over an interval.
struct ForceMeans {
  Vec wall_N[wallCount] = {};
  Vec external_N = {0.0, 0.0, 0.0};
  double steps = 0.0;
  void add(const ParticleForceTotals& t) {
    for (int w = 0; w < wallCount; ++w)
      wall_N[w] = {wall_N[w].x + t.wall_N[w].x, wall_N[w].y + t.wall_N[w].y, wall_N[w].z + t.wall_N[w].z};
    external_N = {external_N.x + t.external_N.x, external_N.y + t.external_N.y, external_N.z + t.external_N.z};
    steps += 1.0;
  }
  double wallZ(int w) const { return wall_N[w].z / steps; }
};

ForceMeans runAndSum(DemSystem& sys, int steps) {
  ForceMeans m;
  for (int k = 0; k < steps; ++k) {
    sys.step();
    m.add(sys.lastForceTotals());
  }
  return m;
}

TEST(WallForce, ASphereRestingOnThePlateIsHeldByItsWeight) {
  DemSystem sys(testing::paperConfig(1.25e-6, 0.02, true), testing::makeState({{1e-3, -2e-3, r, 0, 0, 0}}));
  sys.run(80000);  // 100 ms: the weak dashpot damps the initial drop onto the Hertz overlap
  const double mg = c_mass_kg * g;
  EXPECT_NEAR(sys.lastForceTotals().wall_N[wallPlate].z, mg, 1e-5 * mg) << "the last step's plate force";
  const double p0 = sys.diagnostics().momentum_kg_m_s.z;
  const ForceMeans m = runAndSum(sys, 4000);
  const double dPdt = (sys.diagnostics().momentum_kg_m_s.z - p0) / (m.steps * 1.25e-6);
  std::printf("sphere on the plate: mean plate force / m g - 1 = %.2e over 5 ms, (plate - dP/dt) / m g - 1 = %.2e\n",
              m.wallZ(wallPlate) / mg - 1, (m.wallZ(wallPlate) - dPdt) / mg - 1);
  EXPECT_NEAR(m.wallZ(wallPlate), mg, 1e-9 * mg) << "mean over 5 ms at rest";
  EXPECT_NEAR(m.wallZ(wallPlate) - dPdt, mg, 1e-9 * mg) << "impulse = Delta P + m g T";
  EXPECT_EQ(m.wall_N[wallPlate].x, 0.0) << "a plate contact without slip has no tangential force";
  EXPECT_EQ(m.wall_N[wallPlate].y, 0.0);
  for (int w : {wallCylinder, wallLid}) EXPECT_EQ(m.wall_N[w].z, 0.0) << "wall " << w << " is not touched";
  EXPECT_EQ(m.external_N.z, 0.0) << "no external model";
}

TEST(WallForce, ASettledBedAtRestIsHeldByItsWeightOnThePlateAndTheWall) {
  DemConfig c = testing::paperConfig(1.25e-6, 0.02, true);
  c.bedRadius_m = 4e-3;
  c.domainHeight_m = 0.03;
  c.lid = true;
  PackingConfig pc;
  ParticleState bed = insertParticles(std::vector<double>(300, r), density, c.bedRadius_m, c.domainHeight_m, pc);
  settleBed(bed, c, pc, [](double, double) {});
  DemSystem sys(c, bed);
  sys.run(8000);  // 10 ms of the real contact law after the packing's own relaxation
  const double p0 = sys.diagnostics().momentum_kg_m_s.z;
  const ForceMeans m = runAndSum(sys, 16000);
  const DemDiagnostics d = sys.diagnostics();
  const double weight = 300 * c_mass_kg * g;
  EXPECT_NEAR(d.weight_N, weight, 1e-12 * weight);
  const double walls = m.wallZ(wallPlate) + m.wallZ(wallCylinder) + m.wallZ(wallLid);
  // The closed form: at rest the walls carry the weight. Over 20 ms the bed's momentum changed by
  // Delta P, so the mean is W + Delta P / T exactly (AB3 end terms aside); at rest Delta P / T is
  // far below 1e-4 W.
  const double T = m.steps * c.timeStep_s;
  EXPECT_LT(std::abs(d.momentum_kg_m_s.z - p0) / T, 1e-4 * weight) << "the bed is not at rest";
  std::printf(
      "settled bed of 300: walls / W - 1 = %.2e (plate %.4f W, cylinder %.4f W), dP/dt = %.2e W, "
      "(walls - dP/dt) / W - 1 = %.2e\n",
      walls / weight - 1, m.wallZ(wallPlate) / weight, m.wallZ(wallCylinder) / weight,
      (d.momentum_kg_m_s.z - p0) / T / weight, (walls - (d.momentum_kg_m_s.z - p0) / T) / weight - 1);
  EXPECT_NEAR(walls, weight, 1e-4 * weight) << "plate " << m.wallZ(wallPlate) << " N, cylinder "
                                            << m.wallZ(wallCylinder) << " N, lid " << m.wallZ(wallLid) << " N";
  EXPECT_NEAR(walls - (d.momentum_kg_m_s.z - p0) / T, weight, 1e-6 * weight) << "impulse = Delta P + W T";
  EXPECT_EQ(m.wallZ(wallLid), 0.0) << "the lid at 30 mm is far above the bed";
  EXPECT_GT(m.wallZ(wallPlate), 0.5 * weight) << "the plate carries most of a shallow bed";
}

TEST(ExternalForceTotal, IsTheSumOfTheModelsForces) {
  // Two particles apart, held by 0.2 m g sideways and 1.5 m g up, and 0.5 m g up, given by one
  // model or split between two: the total is (0.2, 0, 2.0) m g either way, for both integrators;
  // no wall is touched.
  for (const Integrator scheme : {Integrator::ab3, Integrator::velocityVerlet})
    for (int models = 1; models <= 2; ++models) {
      DemConfig c = testing::paperConfig(1.25e-6, 0.02, true);
      c.integrator = scheme;
      c.domainHeight_m = 1.0;
      DemSystem sys(c, testing::makeState({{0, 0, 0.3, 0, 0, 0}, {0.01, 0, 0.6, 0, 0, 0}}));
      const double mg = sys.state().mass[0] * g;
      testing::HeldForce whole({0.2 * mg, 0.0}, {1.5 * mg, 0.5 * mg});
      testing::HeldForce lift({0.0, 0.0}, {1.0 * mg, 0.5 * mg}), rest({0.2 * mg, 0.0}, {0.5 * mg, 0.0});
      if (models == 1)
        sys.addExternalForce(&whole);
      else
        sys.addExternalForce(&lift), sys.addExternalForce(&rest);
      const ForceMeans m = runAndSum(sys, 100);
      const Vec last = sys.lastForceTotals().external_N;
      EXPECT_EQ(last.x, 0.2 * mg) << "integrator " << static_cast<int>(scheme) << ", models " << models;
      EXPECT_EQ(last.y, 0.0);
      EXPECT_EQ(last.z, 1.5 * mg + 0.5 * mg);
      EXPECT_NEAR(m.external_N.z / m.steps, 2.0 * mg, 1e-14 * mg);  // (100 sums, each rounding by <= 1 ulp)
      for (int w = 0; w < wallCount; ++w) EXPECT_EQ(m.wall_N[w].z, 0.0);
    }
}

TEST(WallForce, TheTotalsAreTheSameBitsOnOneAndTwoThreads) {
  // 2500 particles (above the parallel threshold) falling and agitated on a lattice at the plate
  // and the wall of a 44 mm tube: every wall is hit in every chunk's turn.
  DemConfig c = testing::paperConfig(1.25e-6, 0.02, true);
  c.bedRadius_m = 0.022;
  c.domainHeight_m = 0.12;
  PackingConfig pc;
  pc.latticeSpacing = 1.02;
  pc.jitter = 0.005;
  ParticleState s = insertParticles(std::vector<double>(2500, r), density, c.bedRadius_m, c.domainHeight_m, pc);
  for (std::size_t i = 0; i < s.size(); ++i) {
    s.velocity.x[i] = 0.3 * (2 * uniform01(5, RngStream::velocityJitter, 3 * i) - 1);
    s.velocity.y[i] = 0.3 * (2 * uniform01(5, RngStream::velocityJitter, 3 * i + 1) - 1);
    s.velocity.z[i] = 0.3 * (2 * uniform01(5, RngStream::velocityJitter, 3 * i + 2) - 1);
  }
  ForceMeans sums[2];
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    DemSystem sys(c, s);
    sums[threads - 1] = runAndSum(sys, 400);
  }
  omp_set_num_threads(2);
  for (int w : {wallCylinder, wallPlate}) {
    EXPECT_NE(sums[0].wall_N[w].z, 0.0) << "wall " << w << " was touched";
    EXPECT_EQ(sums[0].wall_N[w].x, sums[1].wall_N[w].x) << "wall " << w;
    EXPECT_EQ(sums[0].wall_N[w].y, sums[1].wall_N[w].y) << "wall " << w;
    EXPECT_EQ(sums[0].wall_N[w].z, sums[1].wall_N[w].z) << "wall " << w;
  }
}

}  // namespace
}  // namespace fbmr::dem
