#include "common/message_io.h"

#include "common/snapshot_file.h"
#include "common/transport.h"

namespace fbmr {

void OutgoingStream::emit(Topic topic, SnapshotView message) {
  MessageHeader& h = message.header;
  h.magic = c_messageMagic;
  h.version = c_messageVersion;
  h.topic = static_cast<std::uint16_t>(topic);
  h.fields = fieldsOf(message);
  switch (topic) {
    case Topic::frame: h.sequence = totals_.frames++; break;
    case Topic::mr:
      h.sequence = totals_.mrSamples++;
      if (h.sampleIndex + 1 == h.samplesPerWindow) ++totals_.mrWindows;
      break;
    case Topic::end: h.sequence = endSent_++; break;
  }
  for (MessageSink* s : sinks_) s->write(message);
}

void OutgoingStream::finish(EndStatus status, const std::string& reason) {
  totals_.status = static_cast<std::uint32_t>(status);
  SnapshotView end{};
  end.totals = totals_;
  end.endReason = reason;
  emit(Topic::end, end);
}

bool isHdf5Path(const std::string& path) {
  auto endsWith = [&](const char* suffix) {
    const std::string s(suffix);
    return path.size() >= s.size() && path.compare(path.size() - s.size(), s.size(), s) == 0;
  };
  return endsWith(".h5") || endsWith(".hdf5");
}

std::unique_ptr<MessageSource> openSource(const std::string& from, const SourceOptions& options) {
  if (isHdf5Path(from)) return std::make_unique<SnapshotFileReader>(from, options.topics);
  return std::make_unique<Subscriber>(from, options);
}

}  // namespace fbmr
