// Benchmark (not a test): what the gas and its coupling cost on top of the DEM. Runs the
// same bed DEM-only and coupled, alternately, in one process, and prints particle-steps/s for both,
// the overhead and where the coupling's time goes.
//
//   build/bin/coupled_bench STATE.h5 --scene scenes/paper.toml [--steps 400] [--threads N] [--repeat 2]
// The scene must have [fluid]; the DEM-only run uses the same scene without it. STATE.h5 may be a
// coupled run's checkpoint (a fluidised bed): then both runs resume its particle state and
// histories, and the coupled run its gas state too.
#include <omp.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "common/errors.h"
#include "common/scene.h"
#include "simulate/coupling/fluid_coupling.h"
#include "simulate/dem/dem_config.h"
#include "simulate/dem/dem_system.h"
#include "simulate/dem/state_file.h"

int main(int argc, char** argv) {
  using namespace fbmr;
  using namespace fbmr::dem;
  if (argc < 2 || argv[1][0] == '-') {
    std::fprintf(stderr, "usage: coupled_bench STATE.h5 --scene FILE [--steps N] [--threads N] [--repeat N]\n");
    return 2;
  }
  const std::string bed = argv[1];
  int steps = 400, threads = omp_get_num_procs(), repeat = 2;
  std::string scenePath = "scenes/paper.toml";
  for (int k = 2; k + 1 < argc; k += 2) {
    const std::string flag = argv[k], value = argv[k + 1];
    if (flag == "--steps")
      steps = std::atoi(value.c_str());
    else if (flag == "--threads")
      threads = std::atoi(value.c_str());
    else if (flag == "--repeat")
      repeat = std::atoi(value.c_str());
    else if (flag == "--scene")
      scenePath = value;
    else {
      std::fprintf(stderr, "coupled_bench: error: unknown option %s\n", flag.c_str());
      return 2;
    }
  }
  try {
    const Scene scene = Scene::load(scenePath);
    if (!scene.hasTable("fluid")) throw InputError(scenePath + ": coupled_bench needs a scene with [fluid]");
    const DemConfig config = DemConfig::fromScene(scene);
    bool resume = false;  // a coupled run's checkpoint (else a state file or recording)
    try {
      h5::Handle f = h5::openForReading(bed);
      resume = h5::exists(f.get(), std::string("checkpoint/") + c_checkpointPartGroup);
    } catch (const IoError&) {}
    const ParticleState start =
        resume ? readCheckpointState(bed, config.density_kg_m3) : readInitialState(bed, config.density_kg_m3);
    omp_set_num_threads(threads);
    double bestDem = 0.0, bestCoupled = 0.0;
    coupling::CouplingTimings split;
    for (int r = 0; r < repeat; ++r) {
      for (int coupled = 0; coupled < 2; ++coupled) {
        DemSystem sys(config, start, resume ? DemSystem::Ordering::keepOrder : DemSystem::Ordering::sortSpatially);
        if (resume) restoreCheckpoint(bed, sys);
        std::unique_ptr<coupling::FluidCoupling> gas;
        if (coupled) {
          gas = std::make_unique<coupling::FluidCoupling>(scene, config.timeStep_s);
          sys.addExternalForce(gas.get());
          if (resume) restoreCheckpointPart(bed, gas.get());
        }
        sys.run(20);  // warm-up: first list build, AB3 start-up, first voidage
        const coupling::CouplingTimings before = gas ? gas->timings() : coupling::CouplingTimings{};
        const DemTimings demBefore = sys.timings();
        const auto t0 = std::chrono::steady_clock::now();
        sys.run(static_cast<std::uint64_t>(steps));
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double rate = static_cast<double>(steps) * start.size() / s;
        const DemTimings d = sys.timings();
        const double ms = 1e3 / steps;
        // The DEM's own parts: a coupled run also slows them (the coupling's arrays share the caches).
        std::printf(
            "run %d %-8s %.4g particle-steps/s (%.3f s); DEM ms/step: pairs %.3f, neighbours %.3f, integrate %.3f\n", r,
            coupled ? "coupled" : "dem-only", rate, s, (d.pair_s - demBefore.pair_s) * ms,
            (d.neighbour_s - demBefore.neighbour_s) * ms, (d.integrate_s - demBefore.integrate_s) * ms);
        if (!coupled) bestDem = std::max(bestDem, rate);
        if (coupled && rate > bestCoupled) {
          bestCoupled = rate;
          const auto& t = gas->timings();
          split = {t.voidage_s - before.voidage_s, t.interpolateDrag_s - before.interpolateDrag_s,
                   t.gas_s - before.gas_s};
        }
      }
    }
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    const double perStep = 1e3 / steps;
    std::printf("coupled_bench %s%s: %zu particles, %d steps, %d thread(s), gas every %lld particle step(s)\n",
                bed.c_str(), resume ? " (resumed checkpoint)" : "", start.size(), steps, threads,
                static_cast<long long>(scene.getInt("fluid.steps_per_particle_step")));
    std::printf("best: dem-only %.4g, coupled %.4g particle-steps/s: CFD + coupling adds %.1f %% to the DEM step\n",
                bestDem, bestCoupled, 100.0 * (bestDem / bestCoupled - 1.0));
    // Inside the DemSystem the held particle force is added by the DEM's integrate pass (its cost is
    // in the coupled runs' "integrate" above).
    std::printf(
        "coupling per particle step (ms): voidage %.3f, interpolate+drag+spread %.3f, gas %.3f "
        "(the held particle force: in the DEM's integrate); peak RSS %.1f MiB\n",
        split.voidage_s * perStep, split.interpolateDrag_s * perStep, split.gas_s * perStep, usage.ru_maxrss / 1024.0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "coupled_bench: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
