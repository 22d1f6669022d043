// simulate on a prescribed-motion scene (simulate/kinematic/).
#pragma once

#include "common/scene.h"
#include "common/stage.h"

namespace fbmr {

void runKinematic(StageEnv& env, const Scene& scene);

}  // namespace fbmr
