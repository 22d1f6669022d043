#include "simulate/particle_sizes.h"

#include <algorithm>
#include <cmath>

#include "common/constants.h"
#include "common/rng.h"

namespace fbmr {

std::vector<double> particleRadii(std::size_t count, double meanDiameter_m, double spread, std::uint64_t seed) {
  std::vector<double> radii(count, 0.5 * meanDiameter_m);
  if (spread <= 0.0) return radii;
  for (std::size_t i = 0; i < count; ++i) {
    // Box-Muller from two counter-based uniforms.
    const double u1 = 1.0 - uniform01(seed, RngStream::packing, 2 * i);  // (0, 1]
    const double u2 = uniform01(seed, RngStream::packing, 2 * i + 1);
    const double g = std::clamp(std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * c_pi * u2), -4.0, 4.0);
    radii[i] = 0.5 * meanDiameter_m * (1.0 + spread * g);
  }
  return radii;
}

}  // namespace fbmr
