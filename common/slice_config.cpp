#include "common/slice_config.h"

#include "common/scene.h"

namespace fbmr {

SliceConfig SliceConfig::fromScene(const Scene& scene) {
  return {scene.getDouble("slice.tophat_halfwidth_m"), scene.getDouble("slice.gaussian_sigma_m"),
          scene.getDouble("slice.centre_y_m")};
}

}  // namespace fbmr
