// Whole-system DEM checks (docs/physics.md 11, hazards 5 and 23): tangential history,
// coincident particles, escapes (every bound) and NaN, a packed bed at rest, bit-identical restart, 1 thread ==
// 2 threads, the pair loop's blocks (far pairs, block size), and an external force whose linear part
// the integrator adds.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>

#include "common/errors.h"
#include "common/provenance.h"
#include "common/rng.h"
#include "common/scene.h"
#include "simulate/dem/packing.h"
#include "simulate/dem/state_file.h"
#include "tests/simulate/dem/dem_test_support.h"
#include "tests/support/choice_names.h"

namespace fbmr::dem {
namespace {

using testing::P;
constexpr double r = 0.6e-3;

TEST(TangentialHistory, StaysInTheTangentPlaneAndIsErasedWhenTheContactOpens) {
  // B rests obliquely on A (A on the plate): B slides and rolls off, the contact rotates.
  DemConfig c = testing::paperConfig(1.25e-6, 0.02, true);
  DemSystem sys(c, testing::makeState(
                       {{0, 0, r, 0, 0, 0}, {0.5 * r, 0, r + std::sqrt(4 * r * r - 0.25 * r * r) - 1e-8, 0, 0, 0}}));
  bool sawSpring = false, opened = false;
  for (int k = 0; k < 60000 && !opened; ++k) {
    sys.step();
    const auto& list = sys.neighbours();
    if (list.pairCount() == 0) continue;
    const auto& s = sys.state();
    const double dx = s.position.x[1] - s.position.x[0], dy = s.position.y[1] - s.position.y[0],
                 dz = s.position.z[1] - s.position.z[0];
    const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
    const double sx = list.spring.x[0], sy = list.spring.y[0], sz = list.spring.z[0];
    const double len = std::sqrt(sx * sx + sy * sy + sz * sz);
    if (d < 2 * r && len > 1e-14) {  // below ~1e-14 m the spring is round-off from v_t ~ 0
      sawSpring = true;
      // The spring was made tangent to the normal of this step's contact; B has moved since by
      // one step, so allow the rotation of n in one step.
      EXPECT_LT(std::abs(sx * dx + sy * dy + sz * dz) / (d * len), 1e-3) << "step " << k;
    }
    if (sawSpring && d > 2 * r) {
      opened = true;
      sys.step();  // the contact loop sees the gap and forgets the spring
      EXPECT_EQ(sys.neighbours().spring.x[0], 0.0);
      EXPECT_EQ(sys.neighbours().spring.z[0], 0.0);
    }
  }
  EXPECT_TRUE(sawSpring);
  EXPECT_TRUE(opened) << "B never left A";
}

TEST(Hazards, CoincidentParticlesStopTheRunLoudlyWithoutNaN) {
  DemConfig c = testing::paperConfig();
  DemSystem sys(c, testing::makeState({{1e-3, 1e-3, 0.01, 0, 0, 0}, {1e-3, 1e-3, 0.01, 0, 0, 0}}));
  try {
    sys.step();
    FAIL() << "two particles at one point must be an InstabilityError";
  } catch (const InstabilityError& e) {
    EXPECT_NE(std::string(e.what()).find("overlaps particle 1"), std::string::npos) << e.what();
  }
}

// A small settled bed shared by the tests below (300 particles in an 8 mm tube).
struct SmallBed {
  DemConfig config;
  ParticleState state;
  PackingReport report;
};
const SmallBed& smallBed() {
  static const SmallBed bed = [] {
    SmallBed b;
    b.config = testing::paperConfig(1.25e-6, 0.02, true);
    b.config.bedRadius_m = 4e-3;
    b.config.domainHeight_m = 0.03;
    b.config.lid = true;
    PackingConfig pc;
    b.state = insertParticles(std::vector<double>(300, r), 900.0, b.config.bedRadius_m, b.config.domainHeight_m, pc);
    b.report = settleBed(b.state, b.config, pc, [](double, double) {});
    return b;
  }();
  return bed;
}

TEST(Packing, SettlesToRestInsideTheTubeAtAPhysicalPackingFraction) {
  const SmallBed& b = smallBed();
  EXPECT_LT(b.report.finalRmsSpeed_m_s, 5e-3);
  EXPECT_GT(b.report.bed.packingFraction, 0.50);
  EXPECT_LT(b.report.bed.packingFraction, 0.66);
  for (std::size_t i = 0; i < b.state.size(); ++i) {
    const double rc = std::hypot(b.state.position.x[i], b.state.position.y[i]);
    ASSERT_LE(rc + r, b.config.bedRadius_m + 0.01 * r) << "particle " << i << " escaped radially";
    ASSERT_GE(b.state.position.z[i], r - 0.01 * r) << "particle " << i << " below the plate";
  }
  // At rest it stays at rest: no energy gain, no runaway spin (docs/physics.md 11.5).
  DemSystem sys(b.config, b.state);
  sys.run(20000);
  const DemDiagnostics d = sys.diagnostics();
  EXPECT_LT(d.maxSpeed_m_s, 0.02);
  double wMax = 0;
  for (std::size_t i = 0; i < sys.state().size(); ++i)
    wMax = std::max(wMax, std::hypot(sys.state().angularVelocity.x[i], sys.state().angularVelocity.y[i],
                                     sys.state().angularVelocity.z[i]));
  EXPECT_LT(wMax * r, 0.02) << "runaway spin";
}

void expectIdentical(const ParticleState& a, const ParticleState& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_TRUE(a.position == b.position) << "positions differ";
  EXPECT_TRUE(a.velocity == b.velocity) << "velocities differ";
  EXPECT_TRUE(a.angularVelocity == b.angularVelocity) << "angular velocities differ";
  EXPECT_EQ(a.step, b.step);
}

// A dense, agitated start: the bed with random velocities of ~0.3 m/s.
ParticleState agitated(const ParticleState& bed) {
  ParticleState s = bed;
  for (std::size_t i = 0; i < s.size(); ++i) {
    s.velocity.x[i] = 0.3 * (2 * uniform01(5, RngStream::velocityJitter, 3 * i) - 1);
    s.velocity.y[i] = 0.3 * (2 * uniform01(5, RngStream::velocityJitter, 3 * i + 1) - 1);
    s.velocity.z[i] = 0.3 * (2 * uniform01(5, RngStream::velocityJitter, 3 * i + 2) - 1);
  }
  return s;
}

// 2500 particles inserted on a lattice, agitated, falling: above the parallel threshold. With a
// spacing below one diameter every lattice neighbour touches from the first step.
ParticleState fallingLattice(double spacing = 1.02) {
  PackingConfig pc;
  pc.latticeSpacing = spacing;
  pc.jitter = 0.005;
  return agitated(insertParticles(std::vector<double>(2500, r), 900.0, 0.022, 0.12, pc));
}

// `first` written to a checkpoint file and read back into a new system, rows kept as they were.
std::unique_ptr<DemSystem> resumedFromCheckpoint(const DemConfig& c, const DemSystem& first) {
  const auto path = std::filesystem::temp_directory_path() / ("fbmr_restart_" + std::to_string(getpid()) + ".h5");
  const Scene scene = Scene::fromString("[particles]\ncount = " + std::to_string(first.state().size()) + "\n", "test");
  writeState(path.string(), first.state(), scene, Provenance{}, &first);
  auto resumed =
      std::make_unique<DemSystem>(c, readCheckpointState(path.string(), 900.0), DemSystem::Ordering::keepOrder);
  restoreCheckpoint(path.string(), *resumed);
  std::filesystem::remove(path);
  return resumed;
}

TEST(Restart, CheckpointedRunReproducesTheUninterruptedRunBitForBit) {
  const SmallBed& b = smallBed();
  for (Integrator integrator : {Integrator::ab3, Integrator::velocityVerlet}) {
    DemConfig c = b.config;
    c.integrator = integrator;
    DemSystem straight(c, agitated(b.state));
    straight.run(3000);
    DemSystem first(c, agitated(b.state));
    first.run(1500);
    const auto resumed = resumedFromCheckpoint(c, first);
    EXPECT_EQ(resumed->state().pairBlockRows, first.state().pairBlockRows) << "the checkpoint keeps the blocks";
    resumed->run(1500);
    expectIdentical(straight.state(), resumed->state());
  }
}

TEST(Restart, AParallelRunRestartedAcrossARowSortIsBitIdentical) {
  // 2500 particles (the parallel paths: pair blocks, the chunked AB3 pass), rows re-sorted every
  // 100 steps: the restart at step 150 must sort at 200 and 300 exactly as the straight run.
  DemConfig c = testing::paperConfig(1.25e-6, 0.02, true);
  c.sortInterval_steps = 100;
  const ParticleState start = fallingLattice(0.999);
  DemSystem straight(c, start);
  straight.run(350);
  DemSystem first(c, start);
  first.run(150);
  const auto resumed = resumedFromCheckpoint(c, first);
  EXPECT_EQ(resumed->state().sortedAtStep, 100u);
  resumed->run(200);
  EXPECT_EQ(straight.diagnostics().rowSorts, 3u);
  EXPECT_EQ(resumed->diagnostics().rowSorts, 2u);
  ASSERT_EQ(straight.state().id, resumed->state().id) << "the rows must be in the same order";
  expectIdentical(straight.state(), resumed->state());
}

// Runs `steps` steps of sys; returns the far pairs (pairs beyond their block's rows) they met.
std::uint64_t stepsCountingFarPairs(DemSystem& sys, int steps) {
  std::uint64_t far = 0;
  for (int k = 0; k < steps; ++k) {
    sys.step();
    far += sys.lastContacts().farPairContacts;
  }
  return far;
}

TEST(Threads, One2And3ThreadsGiveIdenticalResults) {
  // Above the parallel threshold; 3 threads split the pair blocks unevenly and, on a 2-core
  // machine, wait for a thread that is not running (pair_schedule.h).
  DemConfig c = testing::paperConfig(1.25e-6, 0.02, true);
  const ParticleState start = fallingLattice();
  ParticleState result[3];
  for (int threads = 1; threads <= 3; ++threads) {
    omp_set_num_threads(threads);
    DemSystem sys(c, start);
    sys.run(400);
    result[threads - 1] = sys.state();
    EXPECT_GT(sys.lastContacts().pairContacts, 100u) << "the test needs contacts to mean anything";
  }
  omp_set_num_threads(2);
  expectIdentical(result[0], result[1]);
  expectIdentical(result[0], result[2]);
}

TEST(Threads, BlocksThatChunksStraddleGiveIdenticalResultsOn1_2And3Threads) {
  // Pair blocks of a multiple of 64 rows that is not one of the AB3 pass's 256-row chunks: a
  // thread's last chunk then runs on into the next thread's first block, and must wait for it
  // before it updates those rows (the paper bed's blocks are 384 rows).
  DemConfig c = testing::paperConfig(1.25e-6, 0.02, true);
  const ParticleState start = fallingLattice();
  std::uint32_t rows = DemSystem(c, start).state().pairBlockRows;
  if (rows % 256 == 0) rows += 64;
  ParticleState result[3];
  for (int threads = 1; threads <= 3; ++threads) {
    omp_set_num_threads(threads);
    DemSystem sys(c, start);
    sys.mutableState().pairBlockRows = rows;
    const std::uint64_t far = stepsCountingFarPairs(sys, 400);
    result[threads - 1] = sys.state();
    EXPECT_EQ(far, 0u) << "every pair within its block's rows: the AB3 pass updates rows beside the pairs";
    EXPECT_GT(sys.lastContacts().pairContacts, 100u) << "the test needs contacts to mean anything";
  }
  omp_set_num_threads(2);
  EXPECT_NE(rows % 256, 0u);
  expectIdentical(result[0], result[1]);
  expectIdentical(result[0], result[2]);
}

TEST(PairBlocks, FarPairsGiveTheSameBitsOn1_2And3Threads) {
  // Blocks of 64 rows: most touching pairs reach beyond the rows their block may write and take
  // the serial far-pair path; the bits must still not depend on the thread count.
  DemConfig c = testing::paperConfig(1.25e-6, 0.02, true);
  const ParticleState start = fallingLattice(0.999);
  ParticleState result[3];
  for (int threads = 1; threads <= 3; ++threads) {
    omp_set_num_threads(threads);
    DemSystem sys(c, start);
    sys.mutableState().pairBlockRows = 64;
    const std::uint64_t far = stepsCountingFarPairs(sys, 400);
    result[threads - 1] = sys.state();
    EXPECT_GT(far, 10000u) << "the test needs far pairs to mean anything";
  }
  omp_set_num_threads(2);
  expectIdentical(result[0], result[1]);
  expectIdentical(result[0], result[2]);
}

TEST(PairBlocks, TheBlockSizeChangesOnlyTheRoundingOfTheSums) {
  // One step from the same state with one block (no far pairs), the chosen blocks, and blocks of
  // 64 rows (mostly far pairs): the sums run in other orders, so velocities agree to round-off.
  DemConfig c = testing::paperConfig(1.25e-6, 0.02, true);
  const ParticleState start = fallingLattice(0.999);
  DemSystem chosen(c, start);
  const std::uint32_t rows = chosen.state().pairBlockRows;
  EXPECT_GT(rows, 0u);
  EXPECT_LT(rows, start.size()) << "a sorted bed should get more than one block";
  chosen.step();
  for (std::uint32_t blockRows : {static_cast<std::uint32_t>(start.size()), 64u}) {
    DemSystem other(c, start);
    other.mutableState().pairBlockRows = blockRows;
    other.step();
    ASSERT_GT(other.lastContacts().pairContacts, 500u);
    if (blockRows == 64)
      EXPECT_GT(other.lastContacts().farPairContacts, 200u);
    else
      EXPECT_EQ(other.lastContacts().farPairContacts, 0u);
    const double h = c.timeStep_s;
    for (std::size_t i = 0; i < start.size(); ++i) {
      ASSERT_EQ(other.state().id[i], chosen.state().id[i]);
      // Contact accelerations are at most ~1e3 m/s^2 here; round-off of a sum of ~10 terms ~1e-13 of that.
      ASSERT_NEAR(other.state().velocity.z[i], chosen.state().velocity.z[i], 1e-10 * h * 1e3 + 1e-15)
          << "row " << i << ", blocks of " << blockRows;
      ASSERT_NEAR(other.state().velocity.x[i], chosen.state().velocity.x[i], 1e-10 * h * 1e3 + 1e-15);
    }
  }
}

// The same particles by id: positions of `a` and `b` within tol (m).
void expectSameParticles(const ParticleState& a, const ParticleState& b, double tol) {
  ASSERT_EQ(a.size(), b.size());
  std::vector<std::size_t> rowB(b.size());
  for (std::size_t k = 0; k < b.size(); ++k) rowB[b.id[k]] = k;
  double worst = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const std::size_t m = rowB[a.id[k]];
    worst = std::max({worst, std::abs(a.position.x[k] - b.position.x[m]), std::abs(a.position.y[k] - b.position.y[m]),
                      std::abs(a.position.z[k] - b.position.z[m])});
  }
  EXPECT_LT(worst, tol) << "largest position difference " << worst << " m";
}

TEST(Sorting, ReSortingTheRowsCarriesSpringsAndHistoryAndChangesOnlyRounding) {
  // An agitated settled bed, re-sorted every 100 steps against never: the same particles (by id)
  // end within round-off of each other. A spring dropped or carried with the wrong sign would
  // move particles by ~1e-7 m in this time.
  const SmallBed& b = smallBed();
  DemConfig sorted = b.config, never = b.config;
  sorted.sortInterval_steps = 100;
  never.sortInterval_steps = 0;
  ParticleState start = agitated(b.state);
  DemSystem one(sorted, start), other(never, start);
  std::uint64_t contacts = 0;
  for (int k = 0; k < 450; ++k) {
    one.step();
    other.step();
    contacts += one.lastContacts().pairContacts;
  }
  EXPECT_GT(contacts, 100000u);
  expectSameParticles(one.state(), other.state(), 1e-11);
}

TEST(Sorting, ReSortingRestoresParallelBlocksInAMixedBed) {
  // Rows in a scrambled order (a bed that has mixed since its sort), kept as they are, with
  // small blocks: most touching pairs take the serial far path until the re-sort at step 50.
  DemConfig c = testing::paperConfig(1.25e-6, 0.02, true);
  c.sortInterval_steps = 50;
  ParticleState start = fallingLattice(0.999);
  std::vector<std::uint32_t> scramble(start.size());
  for (std::size_t k = 0; k < scramble.size(); ++k)
    scramble[k] = static_cast<std::uint32_t>((k * 7919) % scramble.size());
  start.permute(scramble);
  DemSystem sys(c, start, DemSystem::Ordering::keepOrder);
  sys.mutableState().pairBlockRows = 256;
  sys.step();
  EXPECT_GT(sys.lastContacts().farPairContacts, 500u);
  for (int k = 1; k < 51; ++k) sys.step();
  EXPECT_GT(sys.lastContacts().pairContacts, 0u);
  EXPECT_EQ(sys.lastContacts().farPairContacts, 0u) << "after the re-sort every pair is within its block's reach";
  EXPECT_LT(sys.state().pairBlockRows, sys.state().size() / 4);
}

TEST(Hazards, ANonFiniteVelocityStopsTheRunNamingTheParticle) {
  DemConfig c = testing::paperConfig(1.25e-6, 0.02, true);
  for (std::size_t n : {std::size_t{2}, std::size_t{2500}}) {  // the serial and the parallel pass
    ParticleState start =
        n == 2 ? testing::makeState({{0, 0, 0.01, 0, 0, 0}, {0.005, 0, 0.01, 0, 0, 0}}) : fallingLattice();
    const std::uint32_t victim = static_cast<std::uint32_t>(n - 1);
    for (std::size_t i = 0; i < n; ++i)
      if (start.id[i] == victim) start.velocity.y[i] = std::numeric_limits<double>::quiet_NaN();
    DemSystem sys(c, start);
    try {
      sys.step();
      FAIL() << "a NaN velocity must be an InstabilityError (" << n << " particles)";
    } catch (const InstabilityError& e) {
      EXPECT_NE(std::string(e.what()).find("particle " + std::to_string(victim) + " has a non-finite"),
                std::string::npos)
          << e.what();
      // The paper's step gives 21 steps per contact: the message must not blame it.
      EXPECT_NE(std::string(e.what()).find("s resolves the contacts (contact time at 2 m/s is"), std::string::npos)
          << e.what();
      EXPECT_EQ(std::string(e.what()).find("too large"), std::string::npos) << e.what();
    }
  }
}

TEST(ExternalForce, OneModelOrTwoGiveTheAnalyticTrajectory) {
  // Two particles apart under gravity and a held force: particle 0 lifted by 1.5 m g and pushed by
  // 0.2 m g sideways (a = (1.962, 0, 4.905) m/s^2), particle 1 by 0.5 m g (a_z = -4.905 m/s^2);
  // 20 ms from rest. Both integrators are exact for a constant acceleration (AB3's forward-Euler
  // start offsets x by -a h^2 / 2); the same force split between two models follows the one
  // model to rounding.
  for (const Integrator scheme : {Integrator::ab3, Integrator::velocityVerlet}) {
    double pos[2][2] = {}, vel[2][2] = {};
    for (int split = 0; split < 2; ++split) {
      DemConfig c = testing::paperConfig(1.25e-6, 0.02, true);
      c.integrator = scheme;
      c.domainHeight_m = 1.0;
      DemSystem sys(c, testing::makeState({{0, 0, 0.3, 0, 0, 0}, {0.01, 0, 0.6, 0, 0, 0}}));
      const double mg = sys.state().mass[0] * 9.81;
      testing::HeldForce whole({0.2 * mg, 0.0}, {1.5 * mg, 0.5 * mg});
      testing::HeldForce lift({0.0, 0.0}, {1.0 * mg, 0.5 * mg}), rest({0.2 * mg, 0.0}, {0.5 * mg, 0.0});
      if (split == 0)
        sys.addExternalForce(&whole);
      else
        sys.addExternalForce(&lift), sys.addExternalForce(&rest);
      sys.run(16000);
      const auto& s = sys.state();
      const std::size_t lifted = s.position.z[0] < s.position.z[1] ? 0 : 1;  // (rows may be sorted)
      pos[split][0] = s.position.z[lifted], pos[split][1] = s.position.x[lifted];
      vel[split][0] = s.velocity.z[lifted], vel[split][1] = s.velocity.z[1 - lifted];
    }
    const double t = 0.02, h = 1.25e-6, az = 0.5 * 9.81, ax = 0.2 * 9.81;
    const double startOffset = scheme == Integrator::ab3 ? 0.5 * h * h : 0.0;
    EXPECT_NEAR(vel[1][0], az * t, 1e-9) << "integrator " << static_cast<int>(scheme);
    EXPECT_NEAR(vel[1][1], -az * t, 1e-9);
    EXPECT_NEAR(pos[1][0], 0.3 + 0.5 * az * t * t - startOffset * az, 1e-10);
    EXPECT_NEAR(pos[1][1], 0.5 * ax * t * t - startOffset * ax, 1e-10);
    for (int q = 0; q < 2; ++q) {
      EXPECT_NEAR(pos[1][q], pos[0][q], 1e-13);
      EXPECT_NEAR(vel[1][q], vel[0][q], 1e-13);
    }
  }
}

TEST(Hazards, AParticleThatLeavesTheTopStopsTheRun) {
  DemConfig c = testing::paperConfig(1.25e-6, 0.02, false);
  c.domainHeight_m = 0.02;
  c.lid = false;
  DemSystem sys(c, testing::makeState({{0, 0, 0.01, 0, 0, 0}, {0.005, 0.002, 0.02 + 0.6e-3 - 1e-6, 0, 0, 5.0}}));
  try {
    for (int k = 0; k < 10; ++k) sys.step();
    FAIL() << "a particle above the domain must be an InstabilityError";
  } catch (const InstabilityError& e) {
    EXPECT_NE(std::string(e.what()).find("particle 1 left the domain"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("step 1 "), std::string::npos) << e.what();
  }
}

// Every way out of the domain, and a non-finite angular velocity, is caught in the step it happens,
// by the serial pass (2 particles) and the parallel one (2500): the AB3 pass's checks are reductions
// over the rows (dem_system.cpp), so each bound is tested on its own. The victim starts 1 um inside
// the bound (the centre may lie up to one radius beyond a wall) and moves 6.25 um out in step 1.
TEST(Hazards, EveryWayOutOfTheDomainStopsTheRunInItsStep) {
  struct Way {
    const char* name;
    P victim;  // x, y, z, vx, vy, vz
    double spin_rad_s;
    const char* message;
  };
  DemConfig c = testing::paperConfig(1.25e-6, 0.02, false);
  c.domainHeight_m = 0.12;
  const double Rw = c.bedRadius_m, H = c.domainHeight_m, inf = std::numeric_limits<double>::infinity();
  const Way ways[] = {
      {"the wall", {Rw + r - 1e-6, 0, 0.05, 5.0, 0, 0}, 0.0, "left the domain"},
      {"the wall, off an axis", {0.0, -(Rw + r - 1e-6), 0.05, 0, -5.0, 0}, 0.0, "left the domain"},
      {"the plate", {0.0, 0.0, -r + 1e-6, 0, 0, -5.0}, 0.0, "left the domain"},
      {"the top", {0.0, 0.0, H + r - 1e-6, 0, 0, 5.0}, 0.0, "left the domain"},
      {"an infinite spin", {0.0, 0.0, 0.05, 0, 0, 0}, inf, "has a non-finite"},
  };
  for (const Way& way : ways)
    for (std::size_t n : {std::size_t{2}, std::size_t{2500}}) {
      ParticleState start =
          n == 2 ? testing::makeState({{0.01, 0.01, 0.03, 0, 0, 0}, {0, 0, 0.05, 0, 0, 0}}) : fallingLattice();
      const std::uint32_t victim = static_cast<std::uint32_t>(n - 1);
      for (std::size_t i = 0; i < n; ++i)
        if (start.id[i] == victim) {
          start.position.x[i] = way.victim.x, start.position.y[i] = way.victim.y, start.position.z[i] = way.victim.z;
          start.velocity.x[i] = way.victim.vx, start.velocity.y[i] = way.victim.vy, start.velocity.z[i] = way.victim.vz;
          start.angularVelocity.x[i] = way.spin_rad_s;
        }
      DemSystem sys(c, start, DemSystem::Ordering::keepOrder);
      try {
        sys.step();
        ADD_FAILURE() << way.name << ", " << n << " particles: step 1 must be an InstabilityError";
      } catch (const InstabilityError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("particle " + std::to_string(victim) + " " + way.message), std::string::npos)
            << way.name << ", " << n << " particles: " << what;
      }
    }
}

TEST(DemConfig, IntegratorNamesAreTheSchemasChoices) {
  ::fbmr::testing::expectSchemaChoices(c_integratorNames, "integration.scheme");
}

}  // namespace
}  // namespace fbmr::dem
