// Slice selection and the coil's sensitive region (docs/mr-sequence.md, "Physics of one excitation";
// paper eq 5 and section 3.3: the weight is taken at the slice-selective 180° pulse).
#pragma once

#include "common/slice_weights.h"
#include "common/sphere_volume.h"
#include "mrsim/sequence.h"

namespace fbmr::mr {

// The weight of a particle at y (m) in the slice at the 180° pulse: eq 5 (Gaussian, sigma
// slice.gaussian_sigma_m) or eq 3 (top-hat, half-width slice.tophat_halfwidth_m) about slice.centre_y_m.
inline double sliceWeight(const SequenceParams& p, double y_m) noexcept {
  const double offset_m = y_m - p.sliceGeometry.centreY_m;
  return p.slice == SliceShape::gaussian ? gaussianWeight(offset_m, p.sliceGeometry.gaussianSigma_m)
                                         : tophatWeight(offset_m, p.sliceGeometry.tophatHalfwidth_m);
}

// Signal density rho of a particle, proportional to its volume (paper, below eq 7), m^3.
inline double signalDensity(double radius_m) noexcept { return sphereVolume(radius_m); }

// Linear interpolation between two samples at fraction f in [0, 1].
inline double lerp(double a, double b, double f) noexcept { return a + (b - a) * f; }

}  // namespace fbmr::mr
