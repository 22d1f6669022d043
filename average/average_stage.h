// The average executable: frame- and particle-based time-averaged maps from a stream or recording.
#pragma once

#include "common/stage.h"

namespace fbmr {

StageDefinition averageStage();

}  // namespace fbmr
