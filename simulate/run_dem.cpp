#include "simulate/run_dem.h"

#include <cmath>
#include <cstdio>
#include <vector>

#include "common/errors.h"
#include "common/progress.h"
#include "simulate/dem/contact/hertz_tsuji.h"
#include "simulate/dem/dem_system.h"
#include "simulate/dem/packing.h"
#include "simulate/dem/state_file.h"
#include "simulate/output/output_schedule.h"
#include "simulate/particle_sizes.h"
#include "simulate/stage_outputs.h"

namespace fbmr {

using namespace dem;

void addDemOptions(cxxopts::Options& o) {
  o.add_options()("pack", "insert and settle the scene's particles into a bed at rest; write the state to FILE.h5",
                  cxxopts::value<std::string>())(
      "checkpoint", "write a checkpoint (full state, AB3 history, contact springs) to FILE.h5 at the end",
      cxxopts::value<std::string>())(
      "checkpoint-interval-s", "also rewrite the checkpoint every this many simulated seconds",
      cxxopts::value<double>())("restart", "continue from a checkpoint FILE.h5 (bit-identical to an uninterrupted run)",
                                cxxopts::value<std::string>());
}

namespace {

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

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

void logContactModel(const StageEnv& env, const DemConfig& c, const ParticleState& s) {
  const double r = s.radius[0], m = s.mass[0];
  const double Es = contact::effectiveYoungs(c.particle.youngs_pa, c.particle.poisson, c.particle.youngs_pa,
                                             c.particle.poisson);
  const double tc = contact::hertzContactTime(0.5 * m, Es, 0.5 * r, 0.5);
  env.log("contact: Hertz + Tsuji, alpha_n = " + fmt("%g", c.particle.alphaN) + " (restitution ~" +
          fmt("%.3f", c.impliedRestitution()) + "), Hertz contact time at 0.5 m/s " + fmt("%.3g", tc * 1e6) +
          " us = " + fmt("%.1f", tc / c.timeStep_s) + " steps of " + fmt("%.3g", c.timeStep_s * 1e6) + " us");
  if (tc / c.timeStep_s < 10)
    env.log("warning: fewer than 10 steps per collision; expect lost energy or an InstabilityError");
}

ParticleState initialState(const StageEnv& env, const Scene& scene, const DemConfig& c) {
  if (env.args().count("restart")) return readCheckpointState(env.args()["restart"].as<std::string>(), c.density_kg_m3);
  if (!scene.isSet("particles.from_file"))
    throw InputError(scene.where("particles.from_file") +
                     ": a dem scene starts from a state file; make one with simulate --scene " + scene.source() +
                     " --pack bed.h5");
  ParticleState s = readInitialState(scene.getString("particles.from_file"), c.density_kg_m3);
  const auto count = static_cast<std::size_t>(scene.getInt("particles.count"));
  if (s.size() != count)
    throw InputError(scene.where("particles.count") + " = " + std::to_string(count) + ", but " +
                     scene.getString("particles.from_file") + " holds " + std::to_string(s.size()) + " particles");
  return s;
}

}  // namespace

void runDem(StageEnv& env, const Scene& scene) {
  const DemConfig config = DemConfig::fromScene(scene);
  if (scene.hasTable("fluid"))
    throw InputError(scene.source() + ": [fluid]: the gas phase is not part of this build yet (issue 5); "
                     "remove [fluid] (or --set) to run the DEM alone");
  const auto& a = env.args();
  DemSystem sys(config, initialState(env, scene, config),
                a.count("restart") ? DemSystem::Ordering::keepOrder : DemSystem::Ordering::sortSpatially);
  if (a.count("restart")) restoreCheckpoint(a["restart"].as<std::string>(), sys);
  logContactModel(env, config, sys.state());

  OutputSchedule schedule = OutputSchedule::fromScene(scene);
  auto out = openStageOutputs(env, scene);
  const double dt = config.timeStep_s;
  const auto lastStep = static_cast<std::uint64_t>(std::llround(scene.getDouble("run.duration_s") / dt));
  const std::uint64_t firstStep = sys.state().step;
  const std::string checkpointPath = a.count("checkpoint") ? a["checkpoint"].as<std::string>() : "";
  const double checkpointEvery = a.count("checkpoint-interval-s") ? a["checkpoint-interval-s"].as<double>() : 0.0;
  if (checkpointEvery > 0 && checkpointPath.empty()) throw InputError("--checkpoint-interval-s needs --checkpoint FILE.h5");
  const std::uint64_t checkpointSteps = checkpointEvery > 0 ? std::max<std::uint64_t>(1, std::llround(checkpointEvery / dt)) : 0;
  if (firstStep > lastStep)
    throw InputError("--restart: the checkpoint is at t = " + fmt("%g", sys.state().time_s) +
                     " s, beyond run.duration_s");

  ProgressReporter progress(env.name(), "t [s]", lastStep * dt);
  std::vector<double> position, velocity, radius;
  auto advanceTo = [&](std::uint64_t target) {
    while (sys.state().step < target) {
      throwIfStopRequested(env.name());
      sys.step();
      const std::uint64_t k = sys.state().step;
      if (checkpointSteps && k % checkpointSteps == 0) writeState(checkpointPath, sys.state(), scene, env.provenance(), &sys);
      if ((k & 63) == 0) {
        const auto& st = sys.lastContacts();
        progress.update(sys.state().time_s, static_cast<double>(k - firstStep),
                        "steps, max overlap " + fmt("%.3g", 100 * st.maxOverlapFraction) + " % d, " +
                            fmt("%.2f", 2.0 * st.pairContacts / sys.state().size()) + " contacts/particle");
      }
    }
  };
  try {
    while (auto e = schedule.next()) {
      const auto target = static_cast<std::uint64_t>(std::llround(e->time_s / dt));
      if (target < firstStep) continue;  // before the restart point
      if (target > lastStep) break;
      advanceTo(target);
      pack(sys.state(), position, velocity, radius);
      emitEvent(out->stream, *e, schedule, sys.state().time_s, position, velocity, radius);
      if (e->kind == OutputEvent::Kind::frame && out->recorder) {
        const DemDiagnostics d = sys.diagnostics();
        out->recorder->appendDiagnostics({{"time", sys.state().time_s},
                                          {"kinetic_energy", d.kineticEnergy_j},
                                          {"max_overlap_fraction", d.maxOverlapFraction},
                                          {"contacts_per_particle", d.contactsPerParticle},
                                          {"max_speed", d.maxSpeed_m_s},
                                          {"steps_per_second", (sys.state().step - firstStep) / progress.elapsed_s()}},
                                         {"s", "J", "1", "1", "m/s", "1/s"});
      }
    }
    advanceTo(lastStep);
  } catch (const std::exception& e) {
    out->abort(e.what());
    throw;
  }
  out->stream.finish(EndStatus::complete, "");
  if (!checkpointPath.empty()) writeState(checkpointPath, sys.state(), scene, env.provenance(), &sys);
  const double wall = progress.elapsed_s();
  progress.finish(static_cast<double>(sys.state().step - firstStep));
  const DemDiagnostics d = sys.diagnostics();
  const double particleSteps = static_cast<double>(sys.state().step - firstStep) * sys.state().size();
  std::printf("simulate: %s: %zu particles, %llu steps to t = %.6g s in %.2f s wall (%.3g particle-steps/s); "
              "kinetic energy %.4g J, max overlap %.3g %% d, %.2f contacts/particle, %llu neighbour builds\n",
              scene.source().c_str(), sys.state().size(), static_cast<unsigned long long>(sys.state().step - firstStep),
              sys.state().time_s, wall, particleSteps / wall, d.kineticEnergy_j, 100 * d.maxOverlapFraction,
              d.contactsPerParticle, static_cast<unsigned long long>(d.neighbourBuilds));
}

void runPacking(StageEnv& env, const Scene& scene, const std::string& outPath) {
  DemConfig config = DemConfig::fromScene(scene);
  config.contacts = true;
  const PackingConfig pc = PackingConfig::fromScene(scene);
  const auto count = static_cast<std::size_t>(scene.getInt("particles.count"));
  const auto radii = particleRadii(count, scene.getDouble("particles.diameter_m"),
                                   scene.getDouble("particles.diameter_spread"), pc.seed);
  ParticleState state = insertParticles(radii, config.density_kg_m3, config.bedRadius_m, config.domainHeight_m, pc);
  env.log("inserted " + std::to_string(count) + " particles on a lattice up to z = " +
          fmt("%.4g", measureBed(state, config.bedRadius_m).height_m * 1e3) + " mm; settling");
  ProgressReporter progress(env.name(), "settling t [s]", pc.maxDuration_s);
  const PackingReport r = settleBed(state, config, pc, [&](double t, double speed) {
    throwIfStopRequested(env.name());
    progress.update(t, t, "rms speed " + fmt("%.3g", speed) + " m/s");
  });
  writeState(outPath, state, scene, env.provenance());
  std::printf("simulate --pack: %zu particles settled in %.3g s simulated (%llu steps, %.1f s wall): bed height "
              "%.2f mm, packing fraction %.3f, rms speed %.2g m/s -> %s\n",
              count, r.settleTime_s, static_cast<unsigned long long>(r.steps), progress.elapsed_s(),
              r.bed.height_m * 1e3, r.bed.packingFraction, r.finalRmsSpeed_m_s, outPath.c_str());
}

}  // namespace fbmr
