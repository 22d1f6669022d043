// The values check every consumer of frame and mr messages applies as they arrive (live or from a
// recording): a particle whose position or velocity is not finite, or whose radius is not > 0,
// falls in no voxel and no k-space sum, so a map made without it looks complete but is not.
// Such a message is refused with one line naming its origin, topic, sequence, particle and value.
#pragma once

#include <string>

#include "common/message.h"

namespace fbmr {

// ProtocolError naming `origin` (endpoint or file) on the first non-finite position or velocity
// component or non-positive (or non-finite) radius of `message`.
void checkSnapshotValues(const SnapshotView& message, const std::string& origin);

}  // namespace fbmr
