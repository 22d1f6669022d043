// mrsim benchmark: the paper's full acquisition (2048 excitations x 30,250 particles x 339
// instants x 3 flow values) fed from in-memory kinematic positions, with no stream and nothing
// written. Prints particle-intervals per second for each thread count, and peak memory.
//   mrsim_bench [--particles N] [--windows W] [--threads 1,2] [--field plug|gulf_stream]
#include <omp.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "common/message.h"
#include "common/rng.h"
#include "common/scene.h"
#include "mrsim/acquisition.h"
#include "mrsim/reconstruct.h"

namespace {

using Clock = std::chrono::steady_clock;

// CPU time of the whole process (all threads), s: on a shared machine the fairer figure.
double cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Options {
  std::size_t particles = 30250;
  std::uint32_t windows = 2048;
  std::vector<int> threads{1, 2};
  bool gulf = false;
};

Options parse(int argc, char** argv) {
  Options o;
  for (int a = 1; a + 1 < argc; a += 2) {
    const std::string k = argv[a], v = argv[a + 1];
    if (k == "--particles")
      o.particles = std::stoul(v);
    else if (k == "--windows")
      o.windows = static_cast<std::uint32_t>(std::stoul(v));
    else if (k == "--field")
      o.gulf = v == "gulf_stream";
    else if (k == "--threads") {
      o.threads.clear();
      for (std::size_t p = 0; p < v.size();) {
        const std::size_t q = v.find(',', p);
        o.threads.push_back(std::stoi(v.substr(p, q - p)));
        p = q == std::string::npos ? v.size() : q + 1;
      }
    } else {
      std::fprintf(stderr, "mrsim_bench: unknown option %s\n", k.c_str());
      std::exit(2);
    }
  }
  return o;
}

double peakRss_MiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

// Kinematic bed: particles uniform in the tube (R = 22 mm) up to 30 mm, moving up at
// v(r) (plug: 0.1 m/s; gulf_stream: 0.1 (1 - 2 r^2/R^2)), wrapping periodically at the bed top.
struct Bed {
  std::vector<double> x, y, z0, v;
  explicit Bed(std::size_t n, bool gulf) : x(n), y(n), z0(n), v(n) {
    const double R = 0.022, H = 0.03;
    for (std::size_t i = 0; i < n; ++i) {
      const double r = R * std::sqrt(fbmr::uniform01(1, fbmr::RngStream::initialPositionX, i));
      const double a = 6.283185307179586 * fbmr::uniform01(1, fbmr::RngStream::initialPositionY, i);
      x[i] = r * std::cos(a), y[i] = r * std::sin(a);
      z0[i] = H * fbmr::uniform01(1, fbmr::RngStream::initialPositionZ, i);
      v[i] = gulf ? 0.1 * (1 - 2 * r * r / (R * R)) : 0.1;
    }
  }
  // Serial on purpose: the feed is not what is measured, and a parallel region per sample would
  // time the machine's scheduler on a shared 2-core host.
  void fill(double t, std::vector<double>& pos, std::vector<double>& vel) const {
    const auto n = static_cast<std::int64_t>(x.size());
    for (std::int64_t i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      double z = z0[k] + v[k] * t;
      z -= 0.03 * static_cast<int>(z / 0.03);  // z >= 0: truncation is floor
      pos[3 * k] = x[k], pos[3 * k + 1] = y[k], pos[3 * k + 2] = z;
      vel[3 * k] = 0.0, vel[3 * k + 1] = 0.0, vel[3 * k + 2] = v[k];
    }
  }
};

void run(const Options& o, int threads) {
  omp_set_num_threads(threads);
  const fbmr::Scene scene = fbmr::Scene::fromString("[mr]\n", "bench.toml", {});
  const auto p = fbmr::mr::SequenceParams::fromScene(scene);
  fbmr::mr::Acquisition acq(p, "bench");
  const Bed bed(o.particles, o.gulf);
  std::vector<double> pos(3 * o.particles), vel(3 * o.particles), rad(o.particles, 0.6e-3);
  double feed_s = 0.0, mr_s = 0.0, mrCpu_s = 0.0;
  const int samples = p.samplesPerWindow();
  const auto start = Clock::now();
  const double cpu0 = cpu_s();
  for (std::uint32_t w = 0; w < o.windows; ++w) {
    for (int s = 0; s < samples; ++s) {
      const double t = w * p.excitationInterval_s + s * p.sampleInterval_s;
      const auto a = Clock::now();
      bed.fill(t, pos, vel);
      const auto b = Clock::now();
      const double c0 = cpu_s();
      fbmr::SnapshotView view{};
      view.header.particleCount = o.particles;
      view.header.windowIndex = w;
      view.header.sampleIndex = static_cast<std::uint32_t>(s);
      view.header.samplesPerWindow = static_cast<std::uint32_t>(samples);
      view.header.sampleInterval_s = p.sampleInterval_s;
      view.position = pos;
      if (s == 0) view.velocity = vel, view.radius = rad;
      acq.add(view);
      mrCpu_s += cpu_s() - c0;
      feed_s += std::chrono::duration<double>(b - a).count();
      mr_s += std::chrono::duration<double>(Clock::now() - b).count();
    }
  }
  fbmr::mr::Reconstructor rec(p);
  const auto r0 = Clock::now();
  const auto result = rec.run(acq.kspace(), acq.stats());
  const double rec_s = std::chrono::duration<double>(Clock::now() - r0).count();
  const double total_s = std::chrono::duration<double>(Clock::now() - start).count();
  const double cpuTotal_s = cpu_s() - cpu0;
  const double pi = static_cast<double>(acq.stats().particleIntervals);
  std::printf(
      "threads %d: %u windows x %zu particles x %d instants: mrsim wall %.2f s (%.3g particle-intervals/s), "
      "mrsim CPU %.2f s (%.3g particle-intervals per CPU-s); position generation %.2f s, reconstruction "
      "%.3f s, total wall %.2f s, CPU %.2f s; dropped %llu; peak RSS %.1f MiB\n",
      threads, o.windows, o.particles, samples, mr_s, pi / mr_s, mrCpu_s, pi / mrCpu_s, feed_s, rec_s, total_s,
      cpuTotal_s, static_cast<unsigned long long>(acq.stats().dropped()), peakRss_MiB());
  std::fflush(stdout);
  (void)result;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  for (int t : o.threads) run(o, t);
  return 0;
}
