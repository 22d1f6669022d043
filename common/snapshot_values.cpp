#include "common/snapshot_values.h"

#include <cmath>
#include <span>

#include "common/errors.h"
#include "common/format.h"

namespace fbmr {

namespace {

std::string messageName(const SnapshotView& m, const std::string& origin) {
  return origin + ": " + std::string(topicName(static_cast<Topic>(m.header.topic))) + " #" +
         std::to_string(m.header.sequence);
}

void checkFinite(std::span<const double> values, const char* what, const SnapshotView& m, const std::string& origin) {
  for (std::size_t k = 0; k < values.size(); ++k)
    if (!std::isfinite(values[k]))
      throw ProtocolError(messageName(m, origin) + ": particle " + std::to_string(k / 3) + " has " + what + " " +
                          "xyz"[k % 3] + " = " + formatted("%g", values[k]) + " (not finite)");
}

}  // namespace

void checkSnapshotValues(const SnapshotView& m, const std::string& origin) {
  checkFinite(m.position, "position", m, origin);
  checkFinite(m.velocity, "velocity", m, origin);
  for (std::size_t i = 0; i < m.radius.size(); ++i)
    if (!(m.radius[i] > 0.0) || !std::isfinite(m.radius[i]))
      throw ProtocolError(messageName(m, origin) + ": particle " + std::to_string(i) + " has radius " +
                          formatted("%g", m.radius[i]) + " m (must be finite and > 0)");
}

}  // namespace fbmr
