// Shared pieces of the voidage tests: the paper's particle and grid, points and paths through
// the grid, the reference weights of a finely sampled sphere, random spheres and a bit-for-bit
// comparison of two fields.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "common/constants.h"
#include "common/rng.h"
#include "common/scene.h"
#include "simulate/fluid/cylindrical_grid.h"
#include "simulate/fluid/voidage.h"
#include "simulate/fluid/weight_spread.h"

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

// Random particles of radius c_radius, uniform over the disc r < rMax and zMin <= z < zMax (some
// touching the wall, the plate and the top, as the bounds say); `store` holds the arrays.
inline ParticleSpheres randomSpheres(std::size_t n, std::uint64_t seed, double zMin, double zMax, double rMax,
                                     std::vector<double> (&store)[4]) {
  for (auto& v : store) v.clear();
  for (std::uint64_t k = 0; k < n; ++k) {
    const double rr = rMax * std::sqrt(uniform01(seed, RngStream::initialPositionX, k));
    const double t = 2 * c_pi * uniform01(seed, RngStream::initialPositionY, k);
    store[0].push_back(rr * std::cos(t));
    store[1].push_back(rr * std::sin(t));
    store[2].push_back(zMin + (zMax - zMin) * uniform01(seed, RngStream::initialPositionZ, k));
    store[3].push_back(c_radius);
  }
  return {store[0], store[1], store[2], store[3]};
}

// The same bits in two fields of the same spheres: every cell's solid volume, every weight.
inline void expectSameField(const CylindricalGrid& g, const ParticleSpheres& spheres, const VoidageField& one,
                            const VoidageField& two) {
  for (std::size_t c = 0; c < g.cellCount(); ++c) ASSERT_EQ(one.solidVolume_m3()[c], two.solidVolume_m3()[c]);
  for (std::size_t p = 0; p < spheres.size(); ++p) {
    const auto a = one.weights(p), b = two.weights(p);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) ASSERT_TRUE(a[k].cell == b[k].cell && a[k].weight == b[k].weight);
  }
}

// Hazard 12: random particle forces spread with the field's weights arrive whole in the cells
// (sum_c S_p,c V_c = sum_i F_i to round-off), and interpolating a constant field gives it back.
inline void expectSpreadingConserves(const CylindricalGrid& g, const VoidageField& field, std::uint64_t seed) {
  std::vector<double> force, cellSums(g.cellCount(), 0.0);
  double given = 0.0, scale = 0.0, received = 0.0;
  for (std::uint64_t k = 0; k < field.particleCount(); ++k) {
    force.push_back(3e-6 * (uniform01(seed, RngStream::velocityJitter, k) - 0.3));
    given += force.back(), scale += std::fabs(force.back());
  }
  SpreadScratch scratch;
  spreadInBlocks<1>(
      field, g.cellCount(), [&](std::size_t i) { return std::array<double, 1>{force[i]}; }, {cellSums.data()}, scratch);
  for (double s : cellSums) received += s;
  EXPECT_NEAR(received, given, 1e-14 * scale);
  const std::vector<double> constant(g.cellCount(), 7.25);
  for (std::size_t p = 0; p < field.particleCount(); ++p) ASSERT_NEAR(field.interpolate(p, constant), 7.25, 1e-14);
}

}  // namespace fbmr::fluid::testing
