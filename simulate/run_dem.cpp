#include "simulate/run_dem.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "common/checkpoint_file.h"
#include "common/errors.h"
#include "common/format.h"
#include "common/output_paths.h"
#include "common/progress.h"
#include "simulate/coupling/fluid_coupling.h"
#include "simulate/dem/contact/contact_laws.h"
#include "simulate/dem/contact_time_step.h"
#include "simulate/dem/dem_system.h"
#include "simulate/dem/packing.h"
#include "simulate/dem/state_file.h"
#include "simulate/dem/state_validation.h"
#include "simulate/frame_fields.h"
#include "simulate/output/output_schedule.h"
#include "simulate/particle_sizes.h"
#include "simulate/scene_tables.h"
#include "simulate/stage_outputs.h"

namespace fbmr {

using namespace dem;

void addDemOptions(cxxopts::Options& o) {
  o.add_options()("pack", "insert and settle the scene's particles into a bed at rest; write the state to FILE.h5",
                  cxxopts::value<std::string>())(
      "checkpoint", "write a checkpoint (full state, AB3 history, contact springs, stream position) to FILE.h5 at the end",
      cxxopts::value<std::string>())(
      "checkpoint-interval-s",
      "also rewrite the checkpoint every this many simulated seconds (deferred to the end of an mr window) and "
      "publish a checkpoint message, at which subscribers save their state",
      cxxopts::value<double>())("restart", "continue from a checkpoint FILE.h5 (bit-identical to an uninterrupted run)",
                                cxxopts::value<std::string>())(
      "restart-checkpoint", "restart from checkpoint N: FILE.h5 or the FILE.previous.h5 kept beside it",
      cxxopts::value<int>());
}

namespace {

// Interleaves the SoA state into message arrays (N x 3, N) in particle-id order, so that every
// message of a run (and of its restarts) lists the particles in the same order.
void pack(const ParticleState& s, std::vector<double>& position, std::vector<double>& velocity,
          std::vector<double>& radius) {
  const std::size_t n = s.size();
  position.resize(3 * n);
  velocity.resize(3 * n);
  radius.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = s.id[i];
    position[3 * k] = s.position.x[i];
    position[3 * k + 1] = s.position.y[i];
    position[3 * k + 2] = s.position.z[i];
    velocity[3 * k] = s.velocity.x[i];
    velocity[3 * k + 1] = s.velocity.y[i];
    velocity[3 * k + 2] = s.velocity.z[i];
    radius[k] = s.radius[i];
  }
}

// The law and its time scales in the log; a step beyond AB3's stability limit for the smallest
// particle is refused before the first step (checkContactTimeStep).
void checkAndLogContactModel(const StageEnv& env, const DemConfig& c, const ParticleState& s) {
  const auto smallest = static_cast<std::size_t>(std::min_element(s.radius.begin(), s.radius.end()) - s.radius.begin());
  checkContactTimeStep(c, s.radius[smallest], s.mass[smallest]);
  const double tc = pairContactTime_s(c, s.radius[0], s.mass[0], c_checkImpactSpeed_m_s);
  const Ab3StepLimit limit = ab3StepLimit(c, s.radius[smallest], s.mass[smallest]);
  env.log("contact: " + std::string(contactLawName(c.particle.law)) + " (" +
          std::string(contactLawSummary(c.particle.law)) + "), alpha_n = " + formatted("%g", c.particle.alphaN) +
          " (restitution ~" + formatted("%.3f", impliedRestitution(c.particle)) + "), contact time at " +
          formatted("%g", c_checkImpactSpeed_m_s) + " m/s " + formatted("%.3g", tc * 1e6) + " us = " +
          formatted("%.1f", tc / c.timeStep_s) + " steps of " + formatted("%.3g", c.timeStep_s * 1e6) +
          " us; AB3 limit " + formatted("%.3g", limit.step_s * 1e6) + " us (" + limit.mode + " mode, " +
          formatted("%g", c_fastestImpactSpeed_m_s) + " m/s impact)");
  if (tc / c.timeStep_s < 10)
    env.log("warning: fewer than 10 steps per collision; expect lost energy or an InstabilityError");
}

ParticleState initialState(const Scene& scene, const DemConfig& c, const std::string& restartPath) {
  const StateBounds bounds{c.bedRadius_m, c.domainHeight_m};
  const auto count = static_cast<std::size_t>(scene.getInt("particles.count"));
  auto checkCount = [&](const ParticleState& s, const std::string& path) {
    if (s.size() != count)
      throw InputError(scene.where("particles.count") + " = " + std::to_string(count) + ", but " + path + " holds " +
                       std::to_string(s.size()) + " particles");
  };
  if (!restartPath.empty()) {
    ParticleState s = readCheckpointState(restartPath, c.density_kg_m3);
    validateParticleState(s, restartPath, c_stateFileDatasets, bounds);
    checkCount(s, restartPath);
    return s;
  }
  if (!scene.isSet("particles.from_file"))
    throw InputError(scene.where("particles.from_file") +
                     ": a dem scene starts from a state file; make one with simulate --scene " + scene.source() +
                     " --pack bed.h5");
  const std::string path = scene.getString("particles.from_file");
  ParticleState s = [&] {
    try {
      return readInitialState(path, c.density_kg_m3);
    } catch (const IoError& e) {  // a missing or unreadable file: say which key named it
      throw IoError(scene.where("particles.from_file") + ": " + e.what());
    }
  }();
  validateParticleState(s, path, initialStateDatasets(path), bounds);
  checkCount(s, path);
  return s;
}

// The number of time steps dt in `seconds`, rounded; InputError naming `what` where it cannot be
// counted (not finite, negative, or beyond 2^53, where doubles stop counting steps exactly).
std::uint64_t stepsIn(double seconds, double dt, const std::string& what) {
  const double steps = std::round(seconds / dt);
  if (!(steps >= 0.0 && steps <= 9007199254740992.0))
    throw InputError(what + " = " + formatNumber(seconds) + " s: " + formatNumber(steps) + " steps of " +
                     formatNumber(dt) + " s (integration.time_step_s), more than can be counted");
  return static_cast<std::uint64_t>(steps);
}

void logGasModel(const StageEnv& env, const coupling::FluidCoupling& c) {
  const fluid::GasConfig& g = c.gas().config();
  std::string inlet;
  for (double u : g.inletInterstitial_m_s) inlet += (inlet.empty() ? "" : ", ") + formatted("%.4g", u);
  const fluid::CylindricalGrid& grid = c.grid();
  env.log("gas: model A, isothermal (c_T = " + formatted("%.1f", g.gas.isothermalSoundSpeed_m_s()) + " m/s), grid " +
          std::to_string(grid.annuli()) + " annuli x " + std::to_string(grid.layers()) + " layers = " +
          std::to_string(grid.cellCount()) + " cells; gas step " + formatted("%.3g", g.timeStep_s * 1e6) +
          " us (every " + std::to_string(c.particleStepsPerGasStep()) + " particle steps), acoustic Courant " +
          formatted("%.3f", (g.gas.isothermalSoundSpeed_m_s()) * g.timeStep_s / c.gas().faces().shortestDistance_m()) +
          "; drag " + std::string(c.dragLaw().name) + "; inlet interstitial velocity by annulus [" + inlet +
          "] m/s at voidage " + formatted("%.3g", g.inletVoidage) + "; outlet " +
          (g.outlet == fluid::OutletKind::characteristic
               ? "characteristic (sigma " + formatted("%.3g", g.outletRelaxation) + ")"
               : std::string("fixed pressure")));
}

// The axial forces on the particles summed over steps (DemSystem::lastForceTotals), for their
// means over an interval: each frame's, recorded in /diagnostics, and the run's after the settling.
struct AxialForceSums {
  double wall_N[wallCount] = {}, external_N = 0.0;
  std::uint64_t steps = 0;
  void add(const ParticleForceTotals& t) {
    for (int w = 0; w < wallCount; ++w) wall_N[w] += t.wall_N[w].z;
    external_N += t.external_N.z;
    ++steps;
  }
  double mean(double sum_N) const { return steps ? sum_N / static_cast<double>(steps) : std::nan(""); }
};

// Running means of the gas diagnostics over the output period (for the end-of-run summary).
struct GasAverages {
  double pressureDrop_pa = 0.0, inletMassFlow_kg_s = 0.0;
  std::uint64_t samples = 0;
  AxialForceSums forces;
  void add(const coupling::FluidCoupling& c, const ParticleForceTotals& f) {
    pressureDrop_pa += c.diagnostics().bedPressureDrop_pa;
    inletMassFlow_kg_s += c.gas().diagnostics().inletMassFlow_kg_s;
    forces.add(f);
    ++samples;
  }
};

// The frame's /diagnostics columns of the particles' axial momentum balance: sum_i m_i v_z,i, the
// weight W and the mean axial force of each wall and of the gas (drag + pressure gradient) over the
// steps since the previous frame (since the start or restart for the first; NaN at a frame that no
// step precedes), so that
// (P_z(frame) - P_z(previous)) / interval = gas + cylinder + plate + lid - W (docs/physics.md 3, 5.6).
void addForceBalance(std::vector<std::pair<std::string, double>>& values, std::vector<std::string>& units,
                     const DemDiagnostics& d, const AxialForceSums& f, bool gas) {
  values.insert(values.end(), {{"momentum_z", d.momentum_kg_m_s.z},
                               {"weight", d.weight_N},
                               {"cylinder_force_z", f.mean(f.wall_N[wallCylinder])},
                               {"plate_force_z", f.mean(f.wall_N[wallPlate])},
                               {"lid_force_z", f.mean(f.wall_N[wallLid])}});
  units.insert(units.end(), {"kg m/s", "N", "N", "N", "N"});
  if (!gas) return;
  values.emplace_back("gas_force_z", f.mean(f.external_N));
  units.emplace_back("N");
}

}  // namespace

void runDem(StageEnv& env, const Scene& scene) {
  const DemConfig config = DemConfig::fromScene(scene);
  const auto& a = env.args();
  checkRunOutputPaths(env, scene);
  // Read only for a recording (else the keys are reported unused), before any work.
  const FrameFieldChoice frameChoice = a.count("record") ? FrameFieldChoice::fromScene(scene) : FrameFieldChoice{};
  const std::string restartPath = restartFileOf(env, c_stateFormat);
  DemSystem sys(config, initialState(scene, config, restartPath),
                restartPath.empty() ? DemSystem::Ordering::sortSpatially : DemSystem::Ordering::keepOrder);
  if (restartPath.empty()) env.addInput("particles.from_file", scene.getString("particles.from_file"));
  std::unique_ptr<coupling::FluidCoupling> gas;
  if (scene.hasTable("fluid")) {
    gas = std::make_unique<coupling::FluidCoupling>(scene, config.timeStep_s);
    sys.addExternalForce(gas.get());
  }
  if (!restartPath.empty()) {
    const std::string& path = restartPath;
    restoreCheckpoint(path, sys);
    restoreCheckpointPart(path, gas.get());
  }
  checkAndLogContactModel(env, config, sys.state());
  if (gas) logGasModel(env, *gas);

  OutputSchedule schedule = OutputSchedule::fromScene(scene);
  auto out = openStageOutputs(env, scene);
  std::optional<FrameFieldRecorder> frameFields;
  if (frameChoice.any()) frameFields.emplace(frameChoice, *out->recorder, gas.get(), config.gravity_m_s2);
  ResumedStream resumed(*out, restartPath.empty() ? std::nullopt : readCheckpointStream(restartPath),
                        sys.state().time_s, restartPath);
  const double dt = config.timeStep_s;
  const std::uint64_t lastStep = stepsIn(schedule.duration_s(), dt, scene.where("run.duration_s"));
  const std::uint64_t firstStep = sys.state().step;
  const std::string checkpointPath = a.count("checkpoint") ? a["checkpoint"].as<std::string>() : "";
  const double checkpointEvery = a.count("checkpoint-interval-s") ? a["checkpoint-interval-s"].as<double>() : 0.0;
  if (checkpointEvery > 0 && checkpointPath.empty()) throw InputError("--checkpoint-interval-s needs --checkpoint FILE.h5");
  const std::uint64_t checkpointSteps =
      checkpointEvery > 0 ? std::max<std::uint64_t>(1, stepsIn(checkpointEvery, dt, "--checkpoint-interval-s")) : 0;
  if (firstStep > lastStep)
    throw InputError("--restart: the checkpoint is at t = " + formatted("%g", sys.state().time_s) +
                     " s, beyond run.duration_s");

  const double settle_s = scene.getDouble("run.settle_s");
  env.warnUnreadSceneKeys(scene, c_simulateRunTables, c_packingInputKeys);
  ProgressReporter progress(env.name(), "t [s]", lastStep * dt, "steps/s");
  GasAverages averages;
  AxialForceSums frameForces;  // since the previous frame
  std::vector<double> position, velocity, radius;
  // A checkpoint falls at the first step on or after each multiple of checkpointSteps that is
  // not inside an mr window; at step k it precedes the events of step k, as a restart expects.
  bool checkpointDue = false;
  // A restart at step k sends the events of step k again, so a checkpoint at step k holds the
  // stream's position before them: the final checkpoint, after them, takes it from here.
  std::uint64_t firstEventStep = ~std::uint64_t{0};
  StreamPosition beforeStepEvents = out->stream.position();
  auto checkpoint = [&](const StreamPosition& next) {
    writeState(checkpointPath, sys.state(), scene, env.provenance(), &sys, gas.get(), &next);
  };
  auto advanceTo = [&](std::uint64_t target) {
    while (sys.state().step < target) {
      throwIfStopRequested(env.name());
      sys.step();
      frameForces.add(sys.lastForceTotals());
      const std::uint64_t k = sys.state().step;
      checkpointDue = checkpointDue || (checkpointSteps && k % checkpointSteps == 0);
      if (checkpointDue && !out->stream.insideMrWindow()) {
        publishCheckpoint(*out, env, sys.state().time_s, k, checkpointPath, checkpoint);
        checkpointDue = false;
      }
      if (gas && sys.state().time_s >= settle_s) averages.add(*gas, sys.lastForceTotals());
      if ((k & 63) == 0) {
        const auto& st = sys.lastContacts();
        std::string gasPart;
        if (gas) {
          const auto& cd = gas->diagnostics();
          gasPart = ", dP " + formatted("%.1f", cd.bedPressureDrop_pa) + " Pa, eps " +
                    formatted("%.2f", cd.voidage.minVoidage) + "-" + formatted("%.2f", cd.voidage.maxVoidage);
        }
        progress.update(sys.state().time_s, static_cast<double>(k - firstStep),
                        "max overlap " + formatted("%.3g", 100 * st.maxOverlapFraction) + " % d, " +
                            formatted("%.2f", 2.0 * st.pairContacts / sys.state().size()) + " contacts/particle" +
                            gasPart);
      }
    }
  };
  try {
    while (auto e = schedule.next()) {
      const auto target = static_cast<std::uint64_t>(std::llround(e->time_s / dt));
      if (target < firstStep) {  // before the restart point: sent by the interrupted run
        resumed.skip(*e);
        continue;
      }
      if (target > lastStep) break;
      resumed.check();
      advanceTo(target);
      if (target != firstEventStep) {
        beforeStepEvents = out->stream.position();
        firstEventStep = target;
      }
      if (out->takes(*e)) {
        pack(sys.state(), position, velocity, radius);
        emitEvent(out->stream, *e, schedule, sys.state().time_s, position, velocity, radius);
      } else {
        out->skip(*e, schedule);
      }
      if (e->kind == OutputEvent::Kind::frame && frameFields) frameFields->record(sys.state());
      if (e->kind == OutputEvent::Kind::frame && out->recorder) {
        const DemDiagnostics d = sys.diagnostics();
        // A frame that no step of this run precedes (t = 0, or the first frame after a restart)
        // has no contacts or gas diagnostics yet: a step computes them. They are NaN there, never
        // the zeros or stale values of a solver that has not stepped; what the state itself gives
        // (energy, momentum, bed height) stays.
        const bool stepped = sys.state().step != firstStep;
        const double nan = std::numeric_limits<double>::quiet_NaN();
        auto measured = [stepped, nan](double value) { return stepped ? value : nan; };
        std::vector<std::pair<std::string, double>> values{
            {"time", sys.state().time_s},
            {"kinetic_energy", d.kineticEnergy_j},
            {"max_overlap_fraction", measured(d.maxOverlapFraction)},
            {"contacts_per_particle", measured(d.contactsPerParticle)},
            {"max_speed", d.maxSpeed_m_s},
            {"steps_per_second", (sys.state().step - firstStep) / progress.elapsed_s()}};
        std::vector<std::string> units{"s", "J", "1", "1", "m/s", "1/s"};
        addForceBalance(values, units, d, frameForces, gas != nullptr);
        if (gas) {
          const auto& cd = gas->diagnostics();
          const auto& gd = gas->gas().diagnostics();
          const BedMeasure bed = measureBed(sys.state(), config.bedRadius_m);
          const std::vector<std::pair<std::string, double>> more{
              {"pressure_drop", measured(cd.bedPressureDrop_pa)},
              {"bed_height", bed.height_m},
              {"voidage_min", measured(cd.voidage.minVoidage)},
              {"voidage_mean", measured(cd.voidage.meanVoidage)},
              {"voidage_max", measured(cd.voidage.maxVoidage)},
              {"cells_below_drag_voidage_min", measured(static_cast<double>(cd.voidage.cellsBelowMinimum))},
              {"drag_voidage_clips", measured(static_cast<double>(cd.dragVoidageClips))},
              {"inlet_mass_flow", measured(gd.inletMassFlow_kg_s)},
              {"outlet_mass_flow", measured(gd.outletMassFlow_kg_s)},
              {"gas_mass", measured(gd.gasMass_kg)},
              {"gas_mass_balance_error", measured(gd.massBalanceError)},
              {"drag_force_z", measured(cd.dragForceZ_N)},
              {"pressure_force_z", measured(cd.pressureForceZ_N)},
              {"momentum_exchange_residual", measured(cd.momentumExchangeResidual_N)},
              {"max_gas_speed", measured(gd.maxSpeed_m_s)}};
          const std::vector<std::string> moreUnits{"Pa", "m", "1", "1", "1", "1", "1", "kg/s", "kg/s", "kg", "1",
                                                   "N", "N", "N", "m/s"};
          values.insert(values.end(), more.begin(), more.end());
          units.insert(units.end(), moreUnits.begin(), moreUnits.end());
        }
        out->recorder->appendDiagnostics(values, units);
      }
      if (e->kind == OutputEvent::Kind::frame) frameForces = {};
    }
    advanceTo(lastStep);
  } catch (const std::exception& e) {
    out->abort(e.what());
    throw;
  }
  resumed.check();
  out->stream.finish(EndStatus::complete, "");
  if (!checkpointPath.empty()) {
    const StreamPosition end = firstEventStep == sys.state().step ? beforeStepEvents : out->stream.position();
    writeState(checkpointPath, sys.state(), scene, env.provenance(), &sys, gas.get(), &end);
  }
  const double wall = progress.elapsed_s();
  progress.finish(static_cast<double>(sys.state().step - firstStep));
  out->logSkipped(env);
  const DemDiagnostics d = sys.diagnostics();
  const double particleSteps = static_cast<double>(sys.state().step - firstStep) * sys.state().size();
  std::printf("simulate: %s: %zu particles, %llu steps to t = %.6g s in %.2f s wall (%.3g particle-steps/s); "
              "kinetic energy %.4g J, max overlap %.3g %% d, %.2f contacts/particle, %llu neighbour builds, "
              "%llu row sorts (%llu far pairs in the last step)\n",
              scene.source().c_str(), sys.state().size(), static_cast<unsigned long long>(sys.state().step - firstStep),
              sys.state().time_s, wall, particleSteps / wall, d.kineticEnergy_j, 100 * d.maxOverlapFraction,
              d.contactsPerParticle, static_cast<unsigned long long>(d.neighbourBuilds),
              static_cast<unsigned long long>(d.rowSorts), static_cast<unsigned long long>(d.farPairContacts));
  if (gas) {
    const auto& cd = gas->diagnostics();
    const auto& gd = gas->gas().diagnostics();
    const double n = static_cast<double>(std::max<std::uint64_t>(averages.samples, 1));
    std::printf("simulate: gas: mean bed pressure drop %.2f Pa over t >= %.3g s (%llu steps), now %.2f Pa; mean inlet "
                "mass flow %.4g kg/s; gas mass balance error %.2g; voidage %.3f-%.3f (mean %.3f); %llu drag voidage "
                "clips; momentum exchange residual %.2g N\n",
                averages.pressureDrop_pa / n, settle_s, static_cast<unsigned long long>(averages.samples),
                cd.bedPressureDrop_pa, averages.inletMassFlow_kg_s / n, gd.massBalanceError, cd.voidage.minVoidage,
                cd.voidage.maxVoidage, cd.voidage.meanVoidage, static_cast<unsigned long long>(cd.dragVoidageClips),
                cd.momentumExchangeResidual_N);
    const AxialForceSums& f = averages.forces;
    const double w = d.weight_N;
    std::printf("simulate: axial force on the particles, mean over t >= %.3g s: gas %.5g N (%.4f W), plate %.5g N "
                "(%.4f W), cylinder wall %.5g N (%.4f W), lid %.5g N; weight W = %.5g N\n",
                settle_s, f.mean(f.external_N), f.mean(f.external_N) / w, f.mean(f.wall_N[wallPlate]),
                f.mean(f.wall_N[wallPlate]) / w, f.mean(f.wall_N[wallCylinder]), f.mean(f.wall_N[wallCylinder]) / w,
                f.mean(f.wall_N[wallLid]), w);
  }
}

void runPacking(StageEnv& env, const Scene& scene, const std::string& outPath) {
  checkOutputPath({"--pack", outPath}, {});
  // Held as PATH.partial from here to the commit: the settled bed always has a place to go.
  h5::OutputFile bedFile(outPath);
  DemConfig config = DemConfig::fromScene(scene);
  config.contacts = true;
  const PackingConfig pc = PackingConfig::fromScene(scene);
  const auto count = static_cast<std::size_t>(scene.getInt("particles.count"));
  const auto radii = particleRadii(count, scene.getDouble("particles.diameter_m"),
                                   scene.getDouble("particles.diameter_spread"), pc.seed);
  ParticleState state = insertParticles(radii, config.density_kg_m3, config.bedRadius_m, config.domainHeight_m, pc);
  env.warnUnreadSceneKeys(scene, c_simulatePackTables);
  env.log("inserted " + std::to_string(count) + " particles on a lattice up to z = " +
          formatted("%.4g", measureBed(state, config.bedRadius_m).height_m * 1e3) + " mm; settling");
  ProgressReporter progress(env.name(), "settling t [s]", pc.maxDuration_s, "simulated s/s");
  const PackingReport r = settleBed(state, config, pc, [&](double t, double speed) {
    throwIfStopRequested(env.name());
    progress.update(t, t, "rms speed " + formatted("%.3g", speed) + " m/s");
  });
  writeState(bedFile, state, scene, env.provenance());
  std::printf("simulate --pack: %zu particles settled in %.3g s simulated (%llu steps, %.1f s wall): bed height "
              "%.2f mm, packing fraction %.3f, rms speed %.2g m/s -> %s\n",
              count, r.settleTime_s, static_cast<unsigned long long>(r.steps), progress.elapsed_s(),
              r.bed.height_m * 1e3, r.bed.packingFraction, r.finalRmsSpeed_m_s, outPath.c_str());
}

}  // namespace fbmr
