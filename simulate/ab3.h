// The third-order Adams-Bashforth step shared by the DEM and the gas (docs/physics.md 6.1):
//   y_{n+1} = y_n + h (c0 f_n + c1 f_{n-1} + c2 f_{n-2}),
// with forward Euler for the first step and AB2 for the second (the history depth counts the
// right-hand sides already held: 0, 1, then 2 from the third step on).
#pragma once

#include <algorithm>
#include <array>

namespace fbmr {

struct Ab3Coefficients {
  double c0, c1, c2;  // weights of f_n, f_{n-1}, f_{n-2}
};

// By history depth: Euler (1, 0, 0), AB2 (3/2, -1/2, 0), AB3 (23/12, -16/12, 5/12).
inline constexpr std::array<Ab3Coefficients, 3> c_ab3Coefficients{
    {{1.0, 0.0, 0.0}, {1.5, -0.5, 0.0}, {23.0 / 12.0, -16.0 / 12.0, 5.0 / 12.0}}};

// The coefficients for a history of `depth` right-hand sides (clamped to 0..2).
inline constexpr Ab3Coefficients ab3Coefficients(int depth) noexcept {
  return c_ab3Coefficients[static_cast<std::size_t>(std::clamp(depth, 0, 2))];
}

// The increment h (c0 f0 + c1 f1 + c2 f2) of one AB3 step (inlined into the DEM's SIMD loop too).
inline constexpr double ab3Increment(const Ab3Coefficients& c, double h, double f0, double f1, double f2) noexcept {
  return h * (c.c0 * f0 + c.c1 * f1 + c.c2 * f2);
}

}  // namespace fbmr
