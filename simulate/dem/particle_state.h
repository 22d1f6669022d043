// Particle data of the DEM in structure-of-arrays form, with the Adams-Bashforth history that is
// part of the state (docs/physics.md 6.1, 6.4: it must be saved in checkpoints).
#pragma once

#include <cstdint>
#include <vector>

namespace fbmr::dem {

// Below this many particles a loop runs on one thread: the fork/join would cost more than the work.
inline constexpr std::size_t c_minParallelParticles = 2048;
// Blocks of rows that one pair-loop block may write (contact_forces.cpp), also its number of passes.
inline constexpr std::size_t c_pairBlockColours = 5;

struct Vec3Array {
  std::vector<double> x, y, z;
  void resize(std::size_t n) {
    x.assign(n, 0.0);
    y.assign(n, 0.0);
    z.assign(n, 0.0);
  }
  std::size_t size() const noexcept { return x.size(); }
  void swap(Vec3Array& o) noexcept {
    x.swap(o.x);
    y.swap(o.y);
    z.swap(o.z);
  }
  bool operator==(const Vec3Array&) const = default;
};

struct ParticleState {
  Vec3Array position;                                     // m
  Vec3Array velocity;                                     // m/s
  Vec3Array angularVelocity;                              // rad/s
  std::vector<double> radius, mass, invMass, invInertia;  // m, kg, 1/kg, 1/(kg m^2)

  // AB3 history: derivatives at steps n-1 and n-2 (acceleration, velocity, angular acceleration).
  Vec3Array accel1, accel2, vel1, vel2, alpha1, alpha2;
  int historyDepth = 0;  // 0: Euler next, 1: AB2 next, 2: AB3

  std::uint64_t step = 0;
  double time_s = 0.0;

  // The particle's identity: row i holds particle id[i]. The DEM keeps rows in a spatial order
  // for cache locality; messages and files name particles by id, so the order never shows.
  std::vector<std::uint32_t> id;
  // Rows per block of the pair loop (contact_forces.cpp): chosen with the order, so that a
  // neighbour's row is at most c_pairBlockColours - 1 blocks beyond its own. Part of the state: a
  // restart keeps the order and so must keep the blocks, or its sums would run in another order.
  // 0: not chosen.
  std::uint32_t pairBlockRows = 0;
  // The step at which the rows were last sorted by position (contact.sort_interval_steps counts
  // from it; checkpointed for the same reason).
  std::uint64_t sortedAtStep = 0;

  std::size_t size() const noexcept { return radius.size(); }
  // Sets radii, masses and inertias (solid spheres, I = 2/5 m r^2), ids 0..N-1, sizes every array.
  void initialise(const std::vector<double>& radii, double density_kg_m3);
  // Reorders every per-particle array: new row k is old row order[k].
  void permute(const std::vector<std::uint32_t>& order);
};

}  // namespace fbmr::dem
