// Particle diameters of a scene: mean particles.diameter_m with relative standard deviation
// particles.diameter_spread (normal, truncated at 4 sigma), drawn from the counter-based RNG so
// particle i gets the same size in every run with the same seed.
#pragma once

#include <cstdint>
#include <vector>

namespace fbmr {

std::vector<double> particleRadii(std::size_t count, double meanDiameter_m, double relativeSpread, std::uint64_t seed);

}  // namespace fbmr
