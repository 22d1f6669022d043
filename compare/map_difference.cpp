#include "compare/map_difference.h"

#include <cmath>

namespace fbmr {

std::vector<bool> comparisonRegion(const MapGrid& grid, double bedRadius_m, double zMax_m) {
  std::vector<bool> region(grid.pixelCount(), false);
  for (int n = 0; n < grid.nz; ++n)
    for (int m = 0; m < grid.nx; ++m)
      region[grid.flatIndex(m, n)] = std::abs(grid.centreX_m(m)) < bedRadius_m && grid.centreZ_m(n) <= zMax_m;
  return region;
}

std::vector<double> comparedVelocity(const VelocityMap& map) {
  std::vector<double> v = map.velocity_m_s;
  if (map.method != "frame2") return v;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (map.weight[i] == 0.0) v[i] = 0.0;  // never occupied: zero in all N_frames frames
  return v;
}

std::vector<bool> commonPixels(const std::vector<bool>& region, const std::vector<std::vector<double>>& maps) {
  std::vector<bool> pixels = region;
  for (const auto& v : maps)
    for (std::size_t i = 0; i < pixels.size(); ++i) pixels[i] = pixels[i] && std::isfinite(v[i]);
  return pixels;
}

SquaredDifference squaredDifference(const std::vector<double>& v, const std::vector<double>& ref,
                                    const std::vector<bool>& pixels) {
  SquaredDifference d;
  double sum = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!pixels[i] || !std::isfinite(v[i]) || !std::isfinite(ref[i])) continue;
    const double diff = v[i] - ref[i];
    sum += diff * diff;
    ++d.pixels;
  }
  d.meanSquare_m2_s2 = d.pixels ? sum / static_cast<double>(d.pixels) : std::nan("");
  return d;
}

}  // namespace fbmr
