// The compare executable: Table 5 of the paper (squared differences from a reference map),
// a CSV of the same, and figures (maps, difference maps, profiles) through compare/figures.py.
#pragma once

#include "common/stage.h"

namespace fbmr {

StageDefinition compareStage();

}  // namespace fbmr
