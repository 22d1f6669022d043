// The gas-particle coupling with particles held still (no DEM): buoyancy of a bed in gas at
// rest, momentum exchange to round-off, the fixed-bed pressure drop against the closed form of
// docs/physics.md 4.3, a particle crossing cells without pressure spikes, and the start-up checks
// (hazards 9, 10, 12, 16, 17, 19).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "common/constants.h"
#include "common/errors.h"
#include "common/rng.h"
#include "common/scene.h"
#include "simulate/coupling/fluid_coupling.h"
#include "simulate/fluid/drag/fluidisation.h"
#include "tests/simulate/fluid/h5_test_support.h"

namespace fbmr::coupling {
namespace {

constexpr double c_diameter = 1.2e-3, c_density = 900.0;

// A simple cubic lattice of spacing a filling r < R, 0 < z < layers a: solid fraction
// (pi/6) d^3 / a^3 on average (the spheres overlap; they are held still).
dem::ParticleState latticeBed(double radius_m, double spacing_m, int layers) {
  std::vector<double> x, y, z;
  const int half = static_cast<int>(radius_m / spacing_m) + 1;
  for (int k = 0; k < layers; ++k)
    for (int i = -half; i <= half; ++i)
      for (int j = -half; j <= half; ++j) {
        const double px = (i + 0.5) * spacing_m, py = (j + 0.5) * spacing_m;
        if (px * px + py * py >= radius_m * radius_m) continue;
        x.push_back(px), y.push_back(py), z.push_back((k + 0.5) * spacing_m);
      }
  dem::ParticleState s;
  s.initialise(std::vector<double>(x.size(), 0.5 * c_diameter), c_density);
  s.position.x = x, s.position.y = y, s.position.z = z;
  return s;
}

std::string bedScene(double superficial, int annuli, int stepsPerGasStep = 1, bool gravity = true) {
  return "[particles]\ncount = 1\n[fluid]\ninlet_profile = \"uniform\"\nsuperficial_velocity_m_s = " +
         std::to_string(superficial) + "\nannuli = " + std::to_string(annuli) +
         "\nsteps_per_particle_step = " + std::to_string(stepsPerGasStep) +
         "\n[bed]\ndiameter_m = " + std::to_string(2 * 4.4e-3 * annuli) + "\n" + (gravity ? "[gravity]\n" : "");
}

// The coupling's force on each particle added to `force`, as the DEM's integrator adds it.
void addForces(FluidCoupling& coupling, const dem::ParticleState& s, dem::Vec3Array& force) {
  const dem::ParticleForces f = coupling.forces(s);
  for (std::size_t i = 0; i < s.size(); ++i) {
    force.x[i] += f.x_N[i];
    force.y[i] += f.y_N[i];
    force.z[i] += f.z_N[i];
  }
}

void advance(FluidCoupling& coupling, dem::ParticleState& s, int steps) {
  dem::Vec3Array force;
  for (int k = 0; k < steps; ++k) {
    force.resize(s.size());
    addForces(coupling, s, force);
    ++s.step;
  }
}

TEST(FluidCoupling, BedInGasAtRestFeelsArchimedesBuoyancyAndNoDrag) {
  // Hazard 9: with particles fixed and the gas at rest, the fluid force is -rho_g V_p g per particle.
  dem::ParticleState s = latticeBed(8.8e-3, 1.1467e-3, 26);
  FluidCoupling coupling(Scene::fromString(bedScene(0.0, 2), "rest.toml"), 1.25e-6);
  advance(coupling, s, 2000);
  const double volume = (4.0 / 3.0) * c_pi * std::pow(0.5 * c_diameter, 3);
  const double archimedes = 1.168 * volume * 9.81 * static_cast<double>(s.size());
  const CouplingDiagnostics& d = coupling.diagnostics();
  std::printf("%zu particles: pressure force %.6g N (Archimedes %.6g N), drag %.3g N\n", s.size(), d.pressureForceZ_N,
              archimedes, d.dragForceZ_N);
  EXPECT_NEAR(d.pressureForceZ_N / archimedes, 1.0, 0.01);
  EXPECT_LT(std::abs(d.dragForceZ_N), 1e-3 * archimedes);
}

TEST(FluidCoupling, MomentumExchangeBalancesToRoundOffEveryStep) {
  // Hazard 12: sum_c S_p,c V_c = sum_i F_d,i, with moving particles straddling every boundary.
  dem::ParticleState s = latticeBed(8.8e-3, 1.1467e-3, 26);
  for (std::size_t i = 0; i < s.size(); ++i) s.velocity.x[i] = 0.1 * std::sin(0.7 * i), s.velocity.z[i] = -0.2;
  FluidCoupling coupling(Scene::fromString(bedScene(0.3, 2), "exchange.toml"), 1.25e-6);
  dem::Vec3Array force;
  for (int k = 0; k < 200; ++k) {
    force.resize(s.size());
    addForces(coupling, s, force);
    const CouplingDiagnostics& d = coupling.diagnostics();
    ASSERT_LT(d.momentumExchangeResidual_N, 1e-13 * (std::abs(d.dragForceZ_N) + 1e-3)) << "step " << k;
    ++s.step;
  }
}

// A bed of uniform voidage on the grid: in every cell of the bottom `layers` layers of a grid of
// `annuli` annuli, `perCell` particle centres on a jittered 5 x 5 x 2 stratification of the cell
// (uniform in expectation, so the volume a particle spills into a neighbour is balanced by the
// neighbour's; far less cell-to-cell scatter than purely random centres, whose looser cells the gas
// would channel through). Top-layer centres stay R below the bed surface so that no volume spills
// above it: the bed is exactly layers x dz high.
dem::ParticleState stratifiedBed(int annuli, int layers, int perCell) {
  const fluid::CylindricalGrid grid(annuli, 4.4e-3, 23, 5e-3);
  const double radius = 0.5 * c_diameter, top = layers * 5e-3 - radius;
  std::vector<double> x, y, z;
  std::uint64_t draw = 0;
  auto u = [&](int stratum, int strata) { return (stratum + uniform01(5, RngStream::packing, draw++)) / strata; };
  for (int layer = 0; layer < layers; ++layer)
    for (int q = 0; q < grid.cellsPerLayer(); ++q) {
      fluid::CellIndex ci = grid.cellIndex(q);
      ci.layer = layer;
      const fluid::CellBounds b = grid.bounds(ci);
      for (int n = 0; n < perCell; ++n) {
        const double r =
            std::sqrt(b.rInner_m * b.rInner_m + u(n % 5, 5) * (b.rOuter_m * b.rOuter_m - b.rInner_m * b.rInner_m));
        const double theta = b.thetaBegin_rad + u((n / 5) % 5, 5) * (b.thetaEnd_rad - b.thetaBegin_rad);
        x.push_back(r * std::cos(theta));
        y.push_back(r * std::sin(theta));
        z.push_back(std::min(b.zBottom_m + u((n / 25) % 2, 2) * (b.zTop_m - b.zBottom_m), top));
      }
    }
  dem::ParticleState s;
  s.initialise(std::vector<double>(x.size(), radius), c_density);
  s.position.x = x, s.position.y = y, s.position.z = z;
  return s;
}

// Runs gas through the held bed until the pressure drop settles; returns it and the bed voidage.
struct FixedBed {
  double pressureDrop_pa, voidage, height_m, dragForce_N;
};
FixedBed fixedBedPressureDrop(double superficial) {
  const int layers = 6;  // 30 mm
  dem::ParticleState s = stratifiedBed(2, layers, 50);
  FluidCoupling coupling(Scene::fromString(bedScene(superficial, 2, 2), "fixed_bed.toml"), 1.25e-6);
  advance(coupling, s, 12000);  // 15 ms: the start-up wave and the outlet relaxation (1.6 ms) are over
  const double height = layers * 5e-3;
  const double solid = static_cast<double>(s.size()) * (4.0 / 3.0) * c_pi * std::pow(0.5 * c_diameter, 3);
  const double voidage = 1.0 - solid / (c_pi * 8.8e-3 * 8.8e-3 * height);
  // The diagnostic already removes the gas head rho_g g H_domain (model A: -dp/dz = rho_g g + S_p / eps).
  return {coupling.diagnostics().bedPressureDrop_pa, voidage, height, coupling.diagnostics().dragForceZ_N};
}

TEST(FluidCoupling, FixedBedPressureDropMatchesTheClosedFormOverAVelocitySweep) {
  // Hazards 9 and 10: -dp/dz - rho_g g = beta U / eps^2 within 2 % (docs/physics.md 4.3).
  const fluid::DragLaw& law = fluid::findDragLaw("beetstra");
  const fluid::BedMaterial material;
  for (double u : {0.05, 0.15, 0.30}) {
    const FixedBed bed = fixedBedPressureDrop(u);
    const double expected = fluid::fixedBedPressureDrop_pa(law, material, bed.voidage, u, bed.height_m);
    // Force balance of the gas (docs/physics.md 5.6): sum_i F_d,i = eps Delta P A.
    const double balance = bed.dragForce_N / (bed.voidage * c_pi * 8.8e-3 * 8.8e-3);
    std::printf(
        "U = %.2f m/s: eps = %.4f, H = %.1f mm: Delta P = %.3f Pa, closed form %.3f Pa (%+.2f %%); "
        "sum F_d / (eps A) = %.3f Pa\n",
        u, bed.voidage, bed.height_m * 1e3, bed.pressureDrop_pa, expected,
        100.0 * (bed.pressureDrop_pa / expected - 1.0), balance);
    EXPECT_NEAR(bed.pressureDrop_pa / expected, 1.0, 0.02) << "U = " << u;
    EXPECT_NEAR(balance / bed.pressureDrop_pa, 1.0, 0.01) << "U = " << u;
  }
}

TEST(FluidCoupling, ParticleCrossingCellsMakesNoPressureSpike) {
  // Hazard 19: one particle at 0.5 m/s through gas at rest crosses a layer plane (z = 5 mm) and a
  // sector plane; the pressure perturbation must stay far below 10 Pa (centroid binning: 3 kPa).
  dem::ParticleState s;
  s.initialise({0.5 * c_diameter}, c_density);
  s.position.x = {6.0e-3}, s.position.y = {-0.4e-3}, s.position.z = {4.0e-3};
  s.velocity.y = {0.35}, s.velocity.z = {0.35};
  FluidCoupling coupling(Scene::fromString(bedScene(0.0, 5, 1, false), "crossing.toml"), 1.25e-6);
  dem::Vec3Array force;
  double worst = 0.0;
  for (int k = 0; k < 6400; ++k) {  // 8 ms: 2.8 mm up and sideways
    force.resize(1);
    addForces(coupling, s, force);
    s.position.y[0] += 1.25e-6 * s.velocity.y[0];
    s.position.z[0] += 1.25e-6 * s.velocity.z[0];
    ++s.step;
    // The impulsive start launches an acoustic pulse (2.6 Pa peak over the first 20 steps: the
    // rho c v of the particle's surface averaged over a cell); after 0.1 ms only the crossing remains.
    if (k < 80) continue;
    for (double p : coupling.gas().pressures()) worst = std::max(worst, std::abs(p - 1e5));
  }
  std::printf("largest pressure perturbation after the start: %.4g Pa\n", worst);
  EXPECT_GT(s.position.z[0], 5.5e-3);
  EXPECT_LT(worst, 0.5);
}

TEST(FluidCoupling, OneThreadAndTwoThreadsGiveTheSameBits) {
  // 9,600 moving particles (above every parallel threshold, two blocks of the spread), with a
  // coupling interval of 3 so that the voidage ramp runs too.
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    dem::ParticleState s = stratifiedBed(2, 12, 50);
    for (std::size_t i = 0; i < s.size(); ++i) {
      s.velocity.x[i] = 0.2 * std::sin(1.3 * i);
      s.velocity.z[i] = 0.3 * std::cos(0.7 * i);
    }
    std::string scene = bedScene(0.5, 2);
    scene.replace(scene.find("[bed]"), 5, "coupling_interval_steps = 3\n[bed]");
    FluidCoupling coupling(Scene::fromString(scene, "threads.toml"), 1.25e-6);
    dem::Vec3Array force;
    for (int k = 0; k < 40; ++k) {
      force.resize(s.size());
      addForces(coupling, s, force);
      for (std::size_t i = 0; i < s.size(); ++i) s.position.z[i] += 1.25e-6 * s.velocity.z[i];
      ++s.step;
    }
    const std::string path = h5test::scratchH5("threads" + std::to_string(threads));
    h5test::saveGroup(path, [&](hid_t g) { coupling.saveCheckpoint(g); });
    const h5test::NumericContents saved = h5test::numericContents(path);
    std::filesystem::remove(path);
    return std::make_pair(saved, force);
  };
  const auto one = run(1), two = run(2);
  omp_set_num_threads(2);
  EXPECT_TRUE(h5test::sameBits(one.first, two.first)) << "gas and coupling state differ between 1 and 2 threads";
  EXPECT_TRUE(one.second == two.second) << "particle forces differ between 1 and 2 threads";
}

TEST(FluidCoupling, StartUpRejectsAGasStepBeyondTheAcousticLimit) {
  // Hazard 16: 4 x 1.25 us = 5 us on 3.46 mm cells gives (c + u) dt / d = 0.43 > 0.3.
  try {
    FluidCoupling coupling(Scene::fromString(bedScene(0.6, 5, 4), "acoustic.toml"), 1.25e-6);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("fluid.steps_per_particle_step"), std::string::npos) << what;
    EXPECT_NE(what.find("docs/physics.md 6.3, hazard 16"), std::string::npos) << what;
  }
}

// A held bed denser than a packing (eps down to 0.27, the drag's voidage clipped at 0.3) through
// which gas flows at 0.3 m/s for 15 ms, gas every 2 particle steps, refreshed every K steps: its
// pressure drop, and the range of it over the last 5 ms.
struct DenseBedRun {
  double pressureDrop_pa, low_pa, high_pa;
};
DenseBedRun denseBed(int interval) {
  dem::ParticleState s = stratifiedBed(2, 6, 58);
  std::string scene = bedScene(0.3, 2, 2);
  scene.replace(scene.find("[bed]"), 5, "coupling_interval_steps = " + std::to_string(interval) + "\n[bed]");
  FluidCoupling coupling(Scene::fromString(scene, "dense.toml"), 1.25e-6);
  DenseBedRun run{0.0, 1e300, -1e300};
  dem::Vec3Array force;
  for (int k = 0; k < 12000; ++k) {
    force.resize(s.size());
    addForces(coupling, s, force);
    ++s.step;
    const double dp = coupling.diagnostics().bedPressureDrop_pa;
    if (k >= 8000) run.low_pa = std::min(run.low_pa, dp), run.high_pa = std::max(run.high_pa, dp);
    run.pressureDrop_pa = dp;
  }
  return run;
}

TEST(FluidCoupling, LongCouplingIntervalsStayStableInADenseBedWithTheSamePressureDrop) {
  // Hazard 17: a force held over the interval leaves the gas's drag relaxation explicit over all
  // of it unless the held force follows the gas velocity (DragExchange). Without
  // that, this bed diverged from K = 34 on (dt beta / (eps rho_g) = 0.55 over the interval).
  const DenseBedRun every = denseBed(2), long1 = denseBed(80), long2 = denseBed(200);
  for (const auto& [name, r] : {std::pair{"K = 2", every}, std::pair{"K = 80", long1}, std::pair{"K = 200", long2}})
    std::printf("%-8s Delta P = %.4f Pa, over the last 5 ms %.4f - %.4f Pa\n", name, r.pressureDrop_pa, r.low_pa,
                r.high_pa);
  EXPECT_GT(every.pressureDrop_pa, 300.0);  // a dense bed: several times the fluidised bed's
  for (const DenseBedRun& r : {long1, long2}) {
    EXPECT_NEAR(r.pressureDrop_pa / every.pressureDrop_pa, 1.0, 1e-4);
    EXPECT_LT(r.high_pa - r.low_pa, 0.01);
  }
}

TEST(FluidCoupling, TheImpulseOfTheGasDragResponseReachesTheParticlesWhole) {
  // Moving particles, gas every 2 steps, refreshed every 10: at each refresh the impulse the gas's
  // drag response gave (sum_c J_c) goes to the particles as a force held over the next interval,
  // except in cells left empty, which keep it. Nothing is lost or made.
  dem::ParticleState s = stratifiedBed(2, 12, 30);
  for (std::size_t i = 0; i < s.size(); ++i) {
    s.velocity.x[i] = 0.2 * std::sin(1.3 * i);
    s.velocity.z[i] = 0.3 * std::cos(0.7 * i);
  }
  const int interval = 10;
  std::string scene = bedScene(0.5, 2, 2);
  scene.replace(scene.find("[bed]"), 5, "coupling_interval_steps = " + std::to_string(interval) + "\n[bed]");
  FluidCoupling coupling(Scene::fromString(scene, "response.toml"), 1.25e-6);
  auto impulseZ = [&] {
    const auto& J = coupling.dragExchange().responseImpulse();
    double sum = 0.0;
    for (double v : J[2]) sum += v;
    return sum;
  };
  dem::Vec3Array force;
  double largest = 0.0;
  for (int k = 0; k < 400; ++k) {
    const bool refresh = k % interval == 0;
    const double before = refresh && k > 0 ? impulseZ() : 0.0;
    force.resize(s.size());
    addForces(coupling, s, force);
    for (std::size_t i = 0; i < s.size(); ++i) s.position.z[i] += 1.25e-6 * s.velocity.z[i];
    ++s.step;
    if (!refresh || k == 0) continue;
    const CouplingDiagnostics& d = coupling.diagnostics();
    const double kept = impulseZ(), returned = d.returnedImpulseZ_Ns;
    ASSERT_NEAR(returned + kept, before, 1e-12 * std::abs(before) + 1e-25) << "refresh at step " << k;
    // ... handed on by the held forces: sum_i (F_held - F_d - F_gradp) over the interval.
    double held = 0.0;
    for (double f : coupling.heldForce().z_N) held += f;
    const double handed = (held - d.dragForceZ_N - d.pressureForceZ_N) * interval * 1.25e-6;
    ASSERT_NEAR(handed, returned, 1e-9 * std::abs(d.dragForceZ_N) * interval * 1.25e-6) << "refresh at step " << k;
    largest = std::max(largest, std::abs(returned));
  }
  std::printf("largest impulse handed on at a refresh: %.3g N s\n", largest);
  EXPECT_GT(largest, 0.0);
}

TEST(FluidCoupling, StartUpRejectsAGasStepBeyondTheDragLimit) {
  // Hazard 17: with the drag's voidage allowed down to 0.06 the gas's drag relaxation over a gas
  // step of 2.5 us exceeds 0.54 (the acoustic limit is still met).
  std::string scene = bedScene(0.3, 5, 2);
  scene.replace(scene.find("[bed]"), 5, "drag_voidage_min = 0.06\n[bed]");
  try {
    FluidCoupling coupling(Scene::fromString(scene, "stiff.toml"), 1.25e-6);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    std::printf("%s\n", what.c_str());
    EXPECT_NE(what.find("fluid.steps_per_particle_step"), std::string::npos) << what;
    EXPECT_NE(what.find("docs/physics.md 6.3, hazard 17"), std::string::npos) << what;
  }
}

TEST(FluidCoupling, ACheckpointRestoresBitForBitAndACutShortOneIsRefused) {
  // Restored inside a coupling interval with the drag's response on, the coupling saves again the
  // same bits; a checkpoint with a dataset missing, or of another particle count, is one IoError
  // naming the dataset, never read as garbage.
  dem::ParticleState s = stratifiedBed(2, 2, 10);
  std::string scene = bedScene(0.3, 2, 2);
  scene.replace(scene.find("[bed]"), 5, "coupling_interval_steps = 10\n[bed]");
  FluidCoupling coupling(Scene::fromString(scene, "layout.toml"), 1.25e-6);
  advance(coupling, s, 25);
  const std::string saved = h5test::scratchH5("coupling_saved"), again = h5test::scratchH5("coupling_again");
  h5test::saveGroup(saved, [&](hid_t g) { coupling.saveCheckpoint(g); });
  FluidCoupling restored(Scene::fromString(scene, "layout.toml"), 1.25e-6);
  h5test::restoreGroup(saved, [&](hid_t g, const std::string& file) { restored.restoreCheckpoint(g, file); });
  h5test::saveGroup(again, [&](hid_t g) { restored.saveCheckpoint(g); });
  const h5test::NumericContents contents = h5test::numericContents(saved);
  EXPECT_TRUE(h5test::sameBits(contents, h5test::numericContents(again)));
  for (const char* name : {"drag_force", "voidage_next", "gas/eps_rho", "gas/outlet/velocity", "drag_exchange/impulse"})
    EXPECT_EQ(contents.count(name), 1u) << name;
  struct Broken {
    const char* dataset;
    std::function<void(hid_t)> edit;
  };
  const std::vector<Broken> broken = {
      {"gas/momentum_rate2", [](hid_t g) { H5Ldelete(g, "gas/momentum_rate2", H5P_DEFAULT); }},
      {"drag_force", [](hid_t g) {
         H5Adelete(g, "particles");
         h5::writeAttribute(g, "particles", std::int64_t{11});
       }}};
  for (const Broken& b : broken) {
    const std::string path = h5test::scratchH5("coupling_broken");
    h5test::saveGroup(path, [&](hid_t g) {
      coupling.saveCheckpoint(g);
      b.edit(g);
    });
    FluidCoupling fresh(Scene::fromString(scene, "layout.toml"), 1.25e-6);
    try {
      h5test::restoreGroup(path, [&](hid_t g, const std::string& file) { fresh.restoreCheckpoint(g, file); });
      FAIL() << "a checkpoint without a valid " << b.dataset << " was accepted";
    } catch (const IoError& e) {
      std::printf("%s\n", e.what());
      EXPECT_NE(std::string(e.what()).find(b.dataset), std::string::npos) << e.what();
    }
    std::filesystem::remove(path);
  }
  for (const auto& path : {saved, again}) std::filesystem::remove(path);
}

TEST(FluidCoupling, OverlappingParticlesStopTheRunWithAnInstabilityError) {
  // docs/physics.md 7.4: eps < 0.2 is not a packing; it must stop, not be clipped.
  dem::ParticleState s = latticeBed(4.4e-3, 0.7e-3, 4);
  FluidCoupling coupling(Scene::fromString(bedScene(0.0, 1), "overlap.toml"), 1.25e-6);
  dem::Vec3Array force;
  force.resize(s.size());
  EXPECT_THROW(addForces(coupling, s, force), InstabilityError);
}

}  // namespace
}  // namespace fbmr::coupling
