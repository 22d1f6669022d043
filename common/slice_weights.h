// The slice weights of the paper's section 3.1-3.2 and of the MR slice selection (docs/physics.md,
// docs/mr-sequence.md): stateless laws of the offset y - y_c of a particle from the slice centre
// along y, in metres, shared by average (eq 3, 5, 6) and mrsim (the weight at the 180° pulse).
#pragma once

#include <cmath>

#include "common/sphere_volume.h"

namespace fbmr {

// Eq 3: top-hat slice, 1 for |y - y_c| < halfwidth, else 0 (a particle exactly on the edge is out).
inline double tophatWeight(double offset_m, double halfwidth_m) noexcept {
  return std::abs(offset_m) < halfwidth_m ? 1.0 : 0.0;
}

// Eq 5: Gaussian slice exp(-(y - y_c)^2 / (2 sigma^2)); sigma = 1.165 mm gives 1/10 at 2.5 mm.
inline double gaussianWeight(double offset_m, double sigma_m) noexcept {
  return std::exp(-(offset_m * offset_m) / (2.0 * sigma_m * sigma_m));
}

// Eq 6: volume-weighted Gaussian slice, w_Gaussian * V_p (m^3).
inline double volumeGaussianWeight(double offset_m, double sigma_m, double radius_m) noexcept {
  return gaussianWeight(offset_m, sigma_m) * sphereVolume(radius_m);
}

}  // namespace fbmr
