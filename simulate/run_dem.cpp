#include "simulate/run_dem.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/checkpoint_file.h"
#include "common/errors.h"
#include "common/format.h"
#include "common/output_paths.h"
#include "common/progress.h"
#include "simulate/consulted_keys.h"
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
#include "simulate/run_dem_loop.h"
#include "simulate/scene_tables.h"
#include "simulate/stage_outputs.h"

namespace fbmr {

using namespace dem;

void addDemOptions(cxxopts::Options& o) {
  o.add_options()("pack", "insert and settle the scene's particles into a bed at rest; write the state to FILE.h5",
                  cxxopts::value<std::string>())(
      "checkpoint",
      "write a checkpoint (full state, AB3 history, contact springs, stream position) to FILE.h5 at the end",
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
          formatted("%g", c_checkImpactSpeed_m_s) + " m/s " + formatted("%.3g", tc * 1e6) +
          " us = " + formatted("%.1f", tc / c.timeStep_s) + " steps of " + formatted("%.3g", c.timeStep_s * 1e6) +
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

// InputError for an interval without --checkpoint, a step count that cannot be counted, or a
// restart beyond the run's end.
DemRunPlan planRun(const StageEnv& env, const Scene& scene, const OutputSchedule& schedule, const ParticleState& s,
                   double dt) {
  const auto& a = env.args();
  DemRunPlan plan;
  plan.lastStep = stepsIn(schedule.duration_s(), dt, scene.where("run.duration_s"));
  plan.firstStep = s.step;
  plan.checkpointPath = a.count("checkpoint") ? a["checkpoint"].as<std::string>() : "";
  const double checkpointEvery = a.count("checkpoint-interval-s") ? a["checkpoint-interval-s"].as<double>() : 0.0;
  if (checkpointEvery > 0 && plan.checkpointPath.empty())
    throw InputError("--checkpoint-interval-s needs --checkpoint FILE.h5");
  if (checkpointEvery > 0) {
    const std::uint64_t steps = stepsIn(checkpointEvery, dt, "--checkpoint-interval-s");
    plan.checkpointEvery = StepTrigger(std::max<std::uint64_t>(1, steps));
  }
  if (plan.firstStep > plan.lastStep)
    throw InputError("--restart: the checkpoint is at t = " + formatted("%g", s.time_s) + " s, beyond run.duration_s");
  plan.settle_s = scene.getDouble("run.settle_s");
  return plan;
}

void printRunSummary(const Scene& scene, const DemSystem& sys, std::uint64_t firstStep, double wall_s) {
  const DemDiagnostics d = sys.diagnostics();
  const double particleSteps = static_cast<double>(sys.state().step - firstStep) * sys.state().size();
  std::printf(
      "simulate: %s: %zu particles, %llu steps to t = %.6g s in %.2f s wall (%.3g particle-steps/s); "
      "kinetic energy %.4g J, max overlap %.3g %% d, %.2f contacts/particle, %llu neighbour builds, "
      "%llu row sorts (%llu far pairs in the last step)\n",
      scene.source().c_str(), sys.state().size(), static_cast<unsigned long long>(sys.state().step - firstStep),
      sys.state().time_s, wall_s, particleSteps / wall_s, d.kineticEnergy_j, 100 * d.maxOverlapFraction,
      d.contactsPerParticle, static_cast<unsigned long long>(d.neighbourBuilds),
      static_cast<unsigned long long>(d.rowSorts), static_cast<unsigned long long>(d.farPairContacts));
}

void printGasSummary(const coupling::FluidCoupling& gas, const GasAverages& averages, double settle_s,
                     double weight_N) {
  const auto& cd = gas.diagnostics();
  const auto& gd = gas.gas().diagnostics();
  const double n = static_cast<double>(std::max<std::uint64_t>(averages.samples, 1));
  std::printf(
      "simulate: gas: mean bed pressure drop %.2f Pa over t >= %.3g s (%llu steps), now %.2f Pa; mean inlet "
      "mass flow %.4g kg/s; gas mass balance error %.2g; voidage %.3f-%.3f (mean %.3f); %llu drag voidage "
      "clips; momentum exchange residual %.2g N\n",
      averages.pressureDrop_pa / n, settle_s, static_cast<unsigned long long>(averages.samples), cd.bedPressureDrop_pa,
      averages.inletMassFlow_kg_s / n, gd.massBalanceError, cd.voidage.minVoidage, cd.voidage.maxVoidage,
      cd.voidage.meanVoidage, static_cast<unsigned long long>(cd.dragVoidageClips), cd.momentumExchangeResidual_N);
  const AxialForceSums& f = averages.forces;
  const double w = weight_N;
  std::printf(
      "simulate: axial force on the particles, mean over t >= %.3g s: gas %.5g N (%.4f W), plate %.5g N "
      "(%.4f W), cylinder wall %.5g N (%.4f W), lid %.5g N; weight W = %.5g N\n",
      settle_s, f.mean(f.external_N), f.mean(f.external_N) / w, f.mean(f.wall_N[wallPlate]),
      f.mean(f.wall_N[wallPlate]) / w, f.mean(f.wall_N[wallCylinder]), f.mean(f.wall_N[wallCylinder]) / w,
      f.mean(f.wall_N[wallLid]), w);
}

}  // namespace

void runDem(StageEnv& env, const Scene& scene) {
  const DemConfig config = DemConfig::fromScene(scene);
  const auto& a = env.args();
  checkRunOutputPaths(env, scene);
  // Read only for a recording (else the keys are reported unused), before any work; a listing
  // of the keys a run reads includes them, since a run may record.
  const FrameFieldChoice frameChoice =
      a.count("record") || a.count("list-read-keys") ? FrameFieldChoice::fromScene(scene) : FrameFieldChoice{};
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
  ResumedStream resumed(*out, schedule, restartPath.empty() ? std::nullopt : readCheckpointStream(restartPath),
                        sys.state().time_s, restartPath);
  const DemRunPlan plan = planRun(env, scene, schedule, sys.state(), config.timeStep_s);
  const std::string& checkpointPath = plan.checkpointPath;
  env.warnUnreadSceneKeys(scene, c_simulateRunTables, c_packingInputKeys);
  if (listReadKeysInstead(env, scene)) return;
  const DemRunLoop* saving = nullptr;  // the loop, once built: its output sums go with each checkpoint
  auto checkpoint = [&](const StreamPosition& next) {
    writeState(checkpointPath, sys.state(), scene, env.provenance(), &sys, gas.get(), &next, saving);
  };
  DemRunLoop loop(env, sys, gas.get(), *out, frameFields ? &*frameFields : nullptr, plan, config.bedRadius_m,
                  checkpoint);
  saving = &loop;
  if (!restartPath.empty() && !restoreOutputPart(restartPath, loop))
    env.log(restartPath +
            ": a checkpoint without /checkpoint/output (an older version): the first frame's "
            "interval means and the summary's means cover only the steps after the restart");
  try {
    loop.run(schedule, resumed);
  } catch (const std::exception& e) {
    out->abort(e.what());
    throw;
  }
  resumed.check();
  out->stream.finish(EndStatus::complete, "");
  if (!checkpointPath.empty()) {
    const StreamPosition end = loop.finalCheckpointPosition();
    writeState(checkpointPath, sys.state(), scene, env.provenance(), &sys, gas.get(), &end, &loop,
               CheckpointPoint::endOfRun);
  }
  const double wall = loop.progress().elapsed_s();
  loop.progress().finish(static_cast<double>(sys.state().step - plan.firstStep));
  out->logSkipped(env);
  printRunSummary(scene, sys, plan.firstStep, wall);
  if (gas) printGasSummary(*gas, loop.gasAverages(), plan.settle_s, sys.diagnostics().weight_N);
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
  std::printf(
      "simulate --pack: %zu particles settled in %.3g s simulated (%llu steps, %.1f s wall): bed height "
      "%.2f mm, packing fraction %.3f, rms speed %.2g m/s -> %s\n",
      count, r.settleTime_s, static_cast<unsigned long long>(r.steps), progress.elapsed_s(), r.bed.height_m * 1e3,
      r.bed.packingFraction, r.finalRmsSpeed_m_s, outPath.c_str());
}

}  // namespace fbmr
