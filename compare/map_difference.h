// The paper's eq 11-12: the pixel-mean squared difference of two time-averaged velocity maps,
// over the pixels inside the bed (centre |x| < bed radius) up to a height zmax (centre z <= zmax).
// One table uses one pixel set, N_pixels of eq 11-12: the region's pixels where every compared map
// and the reference are defined (finite), so that its rows differ by their maps alone.
#pragma once

#include <cstddef>
#include <vector>

#include "common/map_file.h"
#include "common/map_grid.h"

namespace fbmr {

// Pixels that take part in the comparison region (before the all-defined test).
std::vector<bool> comparisonRegion(const MapGrid& grid, double bedRadius_m, double zMax_m);

// The velocities a map enters the comparison with. frame2 (eq 1 with v_avg,k = 0 in a frame whose
// voxel holds no particle): a voxel that no frame occupied averages to 0 over N_frames, so it is 0
// here; average writes it as NaN (weight 0 frames: no data). Every other map as written.
std::vector<double> comparedVelocity(const VelocityMap& map);

// The table's one pixel set: the region's pixels where every one of the velocity maps is finite.
std::vector<bool> commonPixels(const std::vector<bool>& region, const std::vector<std::vector<double>>& maps_m_s);

struct SquaredDifference {
  double meanSquare_m2_s2 = 0.0;  // eq 11/12: (1/N) sum (v - v_ref)^2
  std::size_t pixels = 0;         // N: pixels of the set where both maps are defined
};

SquaredDifference squaredDifference(const std::vector<double>& v_m_s, const std::vector<double>& reference_m_s,
                                    const std::vector<bool>& pixels);

}  // namespace fbmr
