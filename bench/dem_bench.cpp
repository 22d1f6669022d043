// Benchmark (not a test): DEM particle-steps per second on a settled bed (a state file from
// simulate --pack) and on the same bed agitated (random velocities of ~0.3 m/s), for 1..max
// threads, with the profile (neighbour, pair, gather + walls, integrate, checks) and peak RSS.
//
//   build/bin/dem_bench BED.h5 [steps=2000] [scene=scenes/paper.toml] [max_threads=cores]
#include <omp.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "common/rng.h"
#include "common/scene.h"
#include "simulate/dem/dem_config.h"
#include "simulate/dem/dem_system.h"
#include "simulate/dem/state_file.h"

int main(int argc, char** argv) {
  using namespace fbmr;
  using namespace fbmr::dem;
  if (argc < 2) {
    std::fprintf(stderr, "usage: dem_bench BED.h5 [steps] [scene]\n");
    return 2;
  }
  const std::string bed = argv[1];
  const int steps = argc > 2 ? std::atoi(argv[2]) : 2000;
  const std::string scenePath = argc > 3 ? argv[3] : "scenes/paper.toml";
  const int maxThreads = argc > 4 ? std::atoi(argv[4]) : omp_get_num_procs();
  try {
    Scene scene = Scene::load(scenePath);
    DemConfig config = DemConfig::fromScene(scene);
    const ParticleState settled = readInitialState(bed, config.density_kg_m3);
    std::printf("dem_bench: %zu particles, %d steps of %.3g s, skin %.3g m, scheme %s\n", settled.size(), steps,
                config.timeStep_s, config.skin_m, config.integrator == Integrator::ab3 ? "ab3" : "velocity_verlet");
    for (const char* label : {"settled", "agitated"}) {
      ParticleState start = settled;
      if (std::string(label) == "agitated")
        for (std::size_t i = 0; i < start.size(); ++i) {
          start.velocity.x[i] = 0.3 * (2 * uniform01(9, RngStream::velocityJitter, 3 * i) - 1);
          start.velocity.y[i] = 0.3 * (2 * uniform01(9, RngStream::velocityJitter, 3 * i + 1) - 1);
          start.velocity.z[i] = 0.3 * (2 * uniform01(9, RngStream::velocityJitter, 3 * i + 2) - 1);
        }
      for (int threads = 1; threads <= maxThreads; ++threads) {
        omp_set_num_threads(threads);
        DemSystem sys(config, start);
        sys.run(20);  // warm-up: first neighbour build, AB3 start
        const auto t0 = std::chrono::steady_clock::now();
        const DemTimings before = sys.timings();
        sys.run(static_cast<std::uint64_t>(steps));
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const DemTimings t = sys.timings();
        const DemDiagnostics d = sys.diagnostics();
        std::printf("  %-8s threads %d: %.3g particle-steps/s (%.2f s); neighbour %.0f%%, pair %.0f%%, gather+walls %.0f%%, "
                    "integrate %.0f%%, checks %.0f%%; %.2f contacts/particle, %llu list builds\n",
                    label, threads, static_cast<double>(steps) * start.size() / s, s,
                    100 * (t.neighbour_s - before.neighbour_s) / s, 100 * (t.pair_s - before.pair_s) / s,
                    100 * (t.gather_s - before.gather_s) / s, 100 * (t.integrate_s - before.integrate_s) / s,
                    100 * (t.check_s - before.check_s) / s, d.contactsPerParticle,
                    static_cast<unsigned long long>(d.neighbourBuilds));
      }
    }
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    std::printf("  peak RSS %.1f MiB\n", usage.ru_maxrss / 1024.0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dem_bench: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
