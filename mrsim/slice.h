// Slice selection and the coil's sensitive region (docs/mr-sequence.md, "Physics of one excitation";
// paper eq 5 and section 3.3: the weight is taken at the slice-selective 180° pulse).
#pragma once

#include <cmath>

#include "mrsim/sequence.h"

namespace fbmr::mr {

// Gaussian slice, paper eq 5: w = exp(-(y - y_c)^2 / (2 sigma^2)); y, y_c, sigma in m; w in [0, 1].
inline double gaussianSliceWeight(double y_m, double centre_m, double sigma_m) noexcept {
  const double d = (y_m - centre_m) / sigma_m;
  return std::exp(-0.5 * d * d);
}

// Top-hat slice, paper eq 3: w = 1 for |y - y_c| < halfwidth, else 0; lengths in m.
inline double tophatSliceWeight(double y_m, double centre_m, double halfwidth_m) noexcept {
  return std::abs(y_m - centre_m) < halfwidth_m ? 1.0 : 0.0;
}

inline double sliceWeight(const SequenceParams& p, double y_m) noexcept {
  return p.slice == SliceShape::gaussian ? gaussianSliceWeight(y_m, p.sliceCentreY_m, p.sliceSigma_m)
                                         : tophatSliceWeight(y_m, p.sliceCentreY_m, p.sliceHalfwidth_m);
}

// Signal density rho of a particle, proportional to its volume (paper, below eq 7): 4/3 pi r^3, m^3.
inline double signalDensity(double radius_m) noexcept {
  return 4.18879020478639098 * radius_m * radius_m * radius_m;
}

// Linear interpolation between two samples at fraction f in [0, 1].
inline double lerp(double a, double b, double f) noexcept { return a + (b - a) * f; }

}  // namespace fbmr::mr
