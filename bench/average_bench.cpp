// Benchmark (not a test): average throughput, all five maps, for the paper's 30,250 particles
// and 2000 frames (the paper: about a minute for its particle-based averaging).
// Frames come from a gulf-stream kinematic field held in memory (a few distinct frames cycled,
// so the benchmark measures averaging, not memory size). Prints wall time per thread count.
//
//   build/bin/average_bench [particles=30250] [frames=2000]
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "average/averaging_methods.h"
#include "simulate/kinematic/kinematic_field.h"

int main(int argc, char** argv) {
  using namespace fbmr;
  const std::size_t particles = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 30250;
  const int frames = argc > 2 ? std::atoi(argv[2]) : 2000;
  constexpr int distinct = 16;

  KinematicConfig k;
  k.field = KinematicFieldKind::gulfStream;
  k.velocity_m_s = 0.2;
  k.count = particles;
  k.diameterSpread = 0.05;
  const KinematicMotion motion(k);
  std::vector<std::vector<double>> pos(distinct, std::vector<double>(3 * particles)),
      vel(distinct, std::vector<double>(3 * particles));
  for (int f = 0; f < distinct; ++f) motion.evaluate(0.01 * f, pos[f], vel[f]);

  const auto& registry = averagingMethodRegistry();
  std::vector<AveragingMethod> all;
  for (const auto& e : registry) all.push_back(e.method);

  std::printf("average_bench: %zu particles x %d frames, all five maps\n", particles, frames);
  const int maxThreads = omp_get_max_threads();
  for (int threads = 1; threads <= maxThreads; ++threads) {
    omp_set_num_threads(threads);
    Averager averager(MapGrid{}, SliceConfig{}, all);
    const auto t0 = std::chrono::steady_clock::now();
    for (int f = 0; f < frames; ++f) averager.addFrame({pos[f % distinct], vel[f % distinct], motion.radius()});
    const auto maps = averager.maps();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("  threads %d: %.3f s, %.3g particle-frames/s (%zu maps)\n", threads, s,
                static_cast<double>(particles) * frames / s, maps.size());
  }
  return 0;
}
