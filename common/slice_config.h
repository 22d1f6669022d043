// The slice that every stage images (paper eq 3, 5; docs/physics.md, docs/mr-sequence.md): the
// slabs of average's particle methods and mrsim's slice selection both come from the scene's
// [slice] table through this one struct, so they cannot differ.
#pragma once

namespace fbmr {

class Scene;

struct SliceConfig {
  double tophatHalfwidth_m = 2.5e-3;  // slice.tophat_halfwidth_m: eq 3, |y - y_c| < halfwidth
  double gaussianSigma_m = 1.165e-3;  // slice.gaussian_sigma_m: eq 5
  double centreY_m = 0.0;             // slice.centre_y_m: y_c
  static SliceConfig fromScene(const Scene& scene);
};

}  // namespace fbmr
