// The paper's eq 11-12: the pixel-mean squared difference of two time-averaged velocity maps,
// over the pixels inside the bed (centre |x| < bed radius) up to a height zmax (centre z <= zmax)
// where both maps are defined (finite).
#pragma once

#include <cstddef>
#include <vector>

#include "common/map_grid.h"

namespace fbmr {

// Pixels that take part in the comparison region (before the both-defined test).
std::vector<bool> comparisonRegion(const MapGrid& grid, double bedRadius_m, double zMax_m);

struct SquaredDifference {
  double meanSquare_m2_s2 = 0.0;  // eq 11/12: (1/N) sum (v - v_ref)^2
  std::size_t pixels = 0;         // N: pixels in the region where both maps are defined
};

SquaredDifference squaredDifference(const std::vector<double>& v_m_s, const std::vector<double>& reference_m_s,
                                    const std::vector<bool>& region);

}  // namespace fbmr
