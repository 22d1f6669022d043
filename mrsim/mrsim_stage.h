// The mrsim executable's stage (common/stage.h):
//   mrsim --scene FILE --from ENDPOINT|FILE.h5 --out FILE.h5 [--set ...] [--threads N] [--timeout-s S]
//   mrsim --reconstruct FILE.h5 --out OUT.h5 [--set mr.mask_threshold=... ...]
//   mrsim --merge A.h5 B.h5 ... --out OUT.h5 [--accept-partial] [--set mr.mask_threshold=... ...]
#pragma once

#include "common/stage.h"

namespace fbmr::mr {

StageDefinition mrsimStage();

}  // namespace fbmr::mr
