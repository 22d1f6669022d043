// Benchmark (not a test): the memory bandwidth the DEM's passes stream against, for 1 and 2
// threads and for working sets from cache-sized to DRAM-sized. Kernels: read (sum of 8 arrays),
// write (fill of 4 arrays), and update (read 8, write 4: the shape of the AB3 pass). Prints GB/s
// of bytes the kernel names (reads + writes; a write's read-for-ownership is not counted).
//
//   bandwidth_bench [--threads N] [--repeat R]      (default: 1 and 2 threads, best of 5)
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

struct Arrays {
  std::vector<std::vector<double>> in, out;
  explicit Arrays(std::size_t n) : in(8), out(4) {
    for (auto& a : in) a.assign(n, 1.0);
    for (auto& a : out) a.assign(n, 0.0);
  }
};

double readKernel(Arrays& a, std::size_t n) {
  double total = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : total)
  for (std::size_t i = 0; i < n; ++i)
    total += a.in[0][i] + a.in[1][i] + a.in[2][i] + a.in[3][i] + a.in[4][i] + a.in[5][i] + a.in[6][i] + a.in[7][i];
  return total;
}

void writeKernel(Arrays& a, std::size_t n, double v) {
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    a.out[0][i] = v;
    a.out[1][i] = v;
    a.out[2][i] = v;
    a.out[3][i] = v;
  }
}

void updateKernel(Arrays& a, std::size_t n, double h) {
  double *o0 = a.out[0].data(), *o1 = a.out[1].data(), *o2 = a.out[2].data(), *o3 = a.out[3].data();
  const double *i0 = a.in[0].data(), *i1 = a.in[1].data(), *i2 = a.in[2].data(), *i3 = a.in[3].data(),
               *i4 = a.in[4].data(), *i5 = a.in[5].data(), *i6 = a.in[6].data(), *i7 = a.in[7].data();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    o0[i] = i0[i] + h * (i1[i] + i2[i]);
    o1[i] = i3[i] + h * (i4[i] + i5[i]);
    o2[i] = i6[i] + h * i7[i];
    o3[i] = i0[i] * h;
  }
}

// Best GB/s over `repeat` timed rounds of kernel calls covering about 2 GB.
template <class F>
double best(F&& kernel, double bytesPerCall, int repeat) {
  const int calls = std::max(1, static_cast<int>(2e9 / bytesPerCall));
  double fastest = 1e300;
  for (int r = 0; r < repeat; ++r) {
    const auto t0 = Clock::now();
    for (int c = 0; c < calls; ++c) kernel(c);
    fastest = std::min(fastest, std::chrono::duration<double>(Clock::now() - t0).count() / calls);
  }
  return bytesPerCall / fastest / 1e9;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> threads = {1, 2};
  int repeat = 5;
  for (int k = 1; k < argc; ++k) {
    const std::string flag = argv[k];
    if (flag == "--threads" && k + 1 < argc)
      threads = {std::atoi(argv[++k])};
    else if (flag == "--repeat" && k + 1 < argc)
      repeat = std::atoi(argv[++k]);
    else {
      std::fprintf(stderr, "bandwidth_bench: error: unknown option %s (usage: [--threads N] [--repeat R])\n",
                   flag.c_str());
      return 2;
    }
  }
  std::printf("%-10s %-8s %12s %12s %12s\n", "set MiB", "threads", "read GB/s", "write GB/s", "update GB/s");
  for (const double mib : {1.0, 4.0, 16.0, 32.0, 64.0, 512.0}) {
    const std::size_t n = static_cast<std::size_t>(mib * 1048576.0 / (12 * sizeof(double)));
    Arrays a(n);
    for (const int t : threads) {
      omp_set_num_threads(t);
      double sink = 0.0;
      const double rd = best([&](int) { sink += readKernel(a, n); }, 8.0 * 8 * n, repeat);
      const double wr = best([&](int c) { writeKernel(a, n, c); }, 4.0 * 8 * n, repeat);
      const double up = best([&](int c) { updateKernel(a, n, 1e-6 * c); }, 12.0 * 8 * n, repeat);
      std::printf("%-10.0f %-8d %12.1f %12.1f %12.1f%s\n", mib, t, rd, wr, up, sink < 0 ? " " : "");
    }
  }
  return 0;
}
