// The volume of a sphere, for the particle-volume weight of eq 6 and the MR signal density, which
// is proportional to a particle's volume (paper, below eq 7).
#pragma once

namespace fbmr {

// 4/3 pi r^3, m^3 (the constant is 4 pi / 3 correctly rounded).
inline double sphereVolume(double radius_m) noexcept {
  constexpr double fourThirdsPi = 4.18879020478639098;
  return fourThirdsPi * radius_m * radius_m * radius_m;
}

}  // namespace fbmr
