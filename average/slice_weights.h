// Slice weighting functions of the paper's section 3.1-3.2: stateless laws, y relative to the
// slice centre, in metres; results are dimensionless (eq 3, 5) or m^3 (eq 6).
#pragma once

#include <cmath>

namespace fbmr {

// Eq 3: top-hat slice, 1 for |y| < halfwidth, else 0 (a particle exactly on the edge is out).
inline double tophatWeight(double y_m, double halfwidth_m) noexcept {
  return std::abs(y_m) < halfwidth_m ? 1.0 : 0.0;
}

// Eq 5: Gaussian slice exp(-y^2 / (2 sigma^2)); sigma = 1.165 mm gives 1/10 at |y| = 2.5 mm.
inline double gaussianWeight(double y_m, double sigma_m) noexcept {
  return std::exp(-(y_m * y_m) / (2.0 * sigma_m * sigma_m));
}

// Volume of a sphere of radius r, 4/3 pi r^3 (m^3).
inline double sphereVolume(double radius_m) noexcept {
  constexpr double fourThirdsPi = 4.18879020478639098;
  return fourThirdsPi * radius_m * radius_m * radius_m;
}

// Eq 6: volume-weighted Gaussian slice, w_Gaussian * V_p (m^3).
inline double volumeGaussianWeight(double y_m, double sigma_m, double radius_m) noexcept {
  return gaussianWeight(y_m, sigma_m) * sphereVolume(radius_m);
}

}  // namespace fbmr
