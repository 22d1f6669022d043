// Shared pieces of the voidage tests: the paper's particle and grid, points and paths through
// the grid, and the reference weights of a finely sampled sphere.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include "common/constants.h"
#include "common/scene.h"
#include "simulate/fluid/cylindrical_grid.h"

namespace fbmr::fluid::testing {

inline constexpr double c_radius = 0.6e-3;  // the paper's particle, m
inline const double c_volume = 4.0 / 3.0 * c_pi * c_radius * c_radius * c_radius;

inline CylindricalGrid paperGrid() { return CylindricalGrid::fromScene(Scene::fromString("[fluid]\n", "grid.toml")); }

struct Point {
  double x, y, z;
};
inline Point polar(double r, double theta, double z) { return {r * std::cos(theta), r * std::sin(theta), z}; }

// Points from a to b, `step` apart (the last one at b).
inline std::vector<Point> line(Point a, Point b, double step) {
  const double len = std::hypot(b.x - a.x, b.y - a.y, b.z - a.z);
  const auto n = static_cast<std::size_t>(std::ceil(len / step));
  std::vector<Point> pts;
  for (std::size_t k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) / n;
    pts.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.z + t * (b.z - a.z)});
  }
  return pts;
}

// Points on the arc of radius r from theta0 to theta1 at height z, about `step` apart.
inline std::vector<Point> arc(double r, double theta0, double theta1, double z, double step) {
  const auto n = static_cast<std::size_t>(std::ceil(r * (theta1 - theta0) / step));
  std::vector<Point> pts;
  for (std::size_t k = 0; k <= n; ++k) {
    const double t = theta0 + (theta1 - theta0) * k / n;
    pts.push_back({r * std::cos(t), r * std::sin(t), z});
  }
  return pts;
}

// Reference weights: the sphere of radius c_radius at p sampled on a cubic lattice of spacing
// R/n, each point binned into its cell.
inline std::vector<double> sampledWeights(const CylindricalGrid& g, const Point& p, int n) {
  std::vector<double> w(g.cellCount(), 0.0);
  double count = 0.0;
  for (int i = -n; i < n; ++i)
    for (int j = -n; j < n; ++j)
      for (int k = -n; k < n; ++k) {
        const double dx = (i + 0.5) / n, dy = (j + 0.5) / n, dz = (k + 0.5) / n;
        if (dx * dx + dy * dy + dz * dz > 1.0) continue;
        w[g.flatIndex(g.locateCartesian(p.x + c_radius * dx, p.y + c_radius * dy, p.z + c_radius * dz))] += 1.0;
        count += 1.0;
      }
  for (double& v : w) v /= count;
  return w;
}

}  // namespace fbmr::fluid::testing
