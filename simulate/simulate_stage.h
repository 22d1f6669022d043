// The simulate executable: runs a scene and publishes/records its snapshots.
#pragma once

#include "common/stage.h"

namespace fbmr {

StageDefinition simulateStage();

}  // namespace fbmr
