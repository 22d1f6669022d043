// Benchmark (not a test): DEM particle-steps per second on a bed read from a state file
// (simulate --pack, or bench/export_state.py's export of the reference codes' bed), with the
// profile of where the time goes. Prints a "Loop time" line and a profile in the layout LAMMPS
// uses, so pipelines/bench-dem-reference.sh tabulates all three codes the same way.
//
//   build/bin/dem_bench STATE.h5 [--steps 2000] [--threads N] [--agitate V_m_s] [--scene scenes/paper.toml]
// --agitate gives every particle a random velocity, Gaussian with rms speed V (no spin).
#include <omp.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "common/constants.h"
#include "common/rng.h"
#include "common/scene.h"
#include "simulate/dem/dem_config.h"
#include "simulate/dem/dem_system.h"
#include "simulate/dem/state_file.h"

namespace {

double gaussian(std::uint64_t index) {
  using namespace fbmr;
  const double u1 = 1.0 - uniform01(9, RngStream::velocityJitter, 2 * index);
  const double u2 = uniform01(9, RngStream::velocityJitter, 2 * index + 1);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * c_pi * u2);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace fbmr;
  using namespace fbmr::dem;
  if (argc < 2 || argv[1][0] == '-') {
    std::fprintf(stderr, "usage: dem_bench STATE.h5 [--steps N] [--threads N] [--agitate V] [--scene FILE]\n");
    return 2;
  }
  const std::string bed = argv[1];
  int steps = 2000, threads = omp_get_num_procs();
  double agitate = 0.0;
  std::string scenePath = "scenes/paper.toml";
  for (int k = 2; k + 1 < argc; k += 2) {
    const std::string flag = argv[k], value = argv[k + 1];
    if (flag == "--steps")
      steps = std::atoi(value.c_str());
    else if (flag == "--threads")
      threads = std::atoi(value.c_str());
    else if (flag == "--agitate")
      agitate = std::atof(value.c_str());
    else if (flag == "--scene")
      scenePath = value;
    else {
      std::fprintf(stderr, "dem_bench: error: unknown option %s\n", flag.c_str());
      return 2;
    }
  }
  try {
    const Scene scene = Scene::load(scenePath);
    const DemConfig config = DemConfig::fromScene(scene);
    ParticleState start = readInitialState(bed, config.density_kg_m3);
    for (std::size_t i = 0; agitate > 0 && i < start.size(); ++i) {
      const double sigma = agitate / std::sqrt(3.0);
      start.velocity.x[i] = sigma * gaussian(3 * i);
      start.velocity.y[i] = sigma * gaussian(3 * i + 1);
      start.velocity.z[i] = sigma * gaussian(3 * i + 2);
    }
    omp_set_num_threads(threads);
    DemSystem sys(config, start);
    sys.run(20);  // warm-up: first neighbour build, AB3 start-up
    const DemTimings before = sys.timings();
    const auto t0 = std::chrono::steady_clock::now();
    sys.run(static_cast<std::uint64_t>(steps));
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const DemTimings t = sys.timings();
    const DemDiagnostics d = sys.diagnostics();
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    const double pair = t.pair_s - before.pair_s, neigh = t.neighbour_s - before.neighbour_s;
    const double modify = (t.walls_s - before.walls_s) + (t.integrate_s - before.integrate_s);
    std::printf("dem_bench %s: %zu particles, %d steps of %.3g s, %d thread(s), agitate %.3g m/s\n", bed.c_str(),
                start.size(), steps, config.timeStep_s, threads, agitate);
    std::printf("Loop time of %.6g on %d procs for %d steps with %zu atoms\n", s, threads, steps, start.size());
    std::printf("Pair   | | %.6g   (pair loop)\n", pair);
    std::printf("Neigh  | | %.6g   (list checks and builds)\n", neigh);
    // (AB3 does the walls inside its update pass, so only velocity Verlet times them apart.)
    std::printf("Modify | | %.6g   (walls and integrate; walls timed apart %.6g)\n", modify,
                t.walls_s - before.walls_s);
    std::printf("Other  | | %.6g   (stability checks and the rest)\n", s - pair - neigh - modify);
    std::printf("particle-steps/s %.4g; %.2f contacts/particle; %llu list builds; peak RSS %.1f MiB\n",
                static_cast<double>(steps) * start.size() / s, d.contactsPerParticle,
                static_cast<unsigned long long>(d.neighbourBuilds), usage.ru_maxrss / 1024.0);
    // What the passes stream (docs/results/dem-scaling.md counts bytes per particle-step from these).
    std::printf("list entries/particle %.2f; pair blocks of %u rows; %llu row sorts\n",
                static_cast<double>(sys.neighbours().partners().size()) / static_cast<double>(start.size()),
                sys.state().pairBlockRows, static_cast<unsigned long long>(d.rowSorts));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dem_bench: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
