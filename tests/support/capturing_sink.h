// A MessageSink for tests that keeps an owned copy of every message written to it.
#pragma once

#include <string>
#include <vector>

#include "common/message_io.h"

namespace fbmr::testing {

class CapturingSink final : public MessageSink {
 public:
  void write(const SnapshotView& m) override {
    Snapshot s;
    s.header = m.header;
    s.position.assign(m.position.begin(), m.position.end());
    s.velocity.assign(m.velocity.begin(), m.velocity.end());
    s.radius.assign(m.radius.begin(), m.radius.end());
    s.totals = m.totals;
    s.endReason = std::string(m.endReason);
    messages.push_back(std::move(s));
  }
  std::vector<Snapshot> messages;
};

}  // namespace fbmr::testing
