#include "common/message_io.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "common/snapshot_file.h"
#include "common/transport.h"

namespace fbmr {

void OutgoingStream::emit(Topic topic, SnapshotView message) {
  MessageHeader& h = message.header;
  h.magic = c_messageMagic;
  h.version = c_messageVersion;
  h.topic = static_cast<std::uint16_t>(topic);
  h.fields = fieldsOf(message);
  number(topic, h);
  for (MessageSink* s : sinks_) s->write(message);
}

void OutgoingStream::skip(Topic topic, SnapshotView message) { number(topic, message.header); }

void OutgoingStream::number(Topic topic, MessageHeader& h) {
  switch (topic) {
    case Topic::frame:
      h.sequence = totals_.frames++;
      break;
    case Topic::mr:
      h.sequence = totals_.mrSamples++;
      insideMrWindow_ = h.sampleIndex + 1 != h.samplesPerWindow;
      if (!insideMrWindow_) ++totals_.mrWindows;
      break;
    case Topic::end:
      h.sequence = endSent_++;
      break;
    case Topic::checkpoint:
      h.sequence = checkpoints_++;
      break;
  }
}

void OutgoingStream::finish(EndStatus status, const std::string& reason) {
  totals_.status = static_cast<std::uint32_t>(status);
  SnapshotView end{};
  end.totals = totals_;
  end.endReason = reason;
  emit(Topic::end, end);
}

StreamPosition OutgoingStream::position() const noexcept {
  return {totals_.frames, totals_.mrSamples, totals_.mrWindows, checkpoints_};
}

StreamPosition OutgoingStream::positionAfterCheckpoint() const noexcept {
  StreamPosition p = position();
  ++p.checkpoints;
  return p;
}

void OutgoingStream::emitCheckpoint(double time_s, std::uint64_t step) {
  if (insideMrWindow_) throw std::logic_error("a checkpoint must not fall inside an mr window");
  SnapshotView v{};
  v.header.time_s = time_s;
  v.checkpoint.next = positionAfterCheckpoint();
  v.checkpoint.step = step;
  emit(Topic::checkpoint, v);
}

void OutgoingStream::resumeAt(const StreamPosition& next) {
  totals_.frames = next.frames;
  totals_.mrSamples = next.mrSamples;
  totals_.mrWindows = next.mrWindows;
  checkpoints_ = next.checkpoints;
  insideMrWindow_ = false;
}

void addAcceptPartialOption(cxxopts::Options& o) {
  o.add_options()("accept-partial",
                  "accept a partial input: replay a recording cut short (FILE.partial.h5, or a killed run's "
                  "FILE.h5.partial) as far as it goes; with --merge, merge a study with members missing");
}

void addStreamKeysOption(cxxopts::Options& o) {
  o.add_options()("keys",
                  "the study's stream key directory (made by simulate --make-keys DIR): CURVE "
                  "authentication and encryption, required for tcp://",
                  cxxopts::value<std::string>());
}

std::string streamKeysDir(const cxxopts::ParseResult& args) {
  return args.count("keys") ? args["keys"].as<std::string>() : std::string();
}

std::int64_t streamPartLimitBytes(std::uint64_t particleCount) {
  constexpr std::uint64_t smallParts_bytes = 64 * 1024;
  constexpr std::uint64_t largest = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max() / 2);
  const std::uint64_t arrayBytes = std::min(particleCount, largest / 24) * 3 * sizeof(double);
  return static_cast<std::int64_t>(2 * arrayBytes + smallParts_bytes);
}

bool isHdf5Path(const std::string& path) {
  auto endsWith = [&](const char* suffix) {
    const std::string s(suffix);
    return path.size() >= s.size() && path.compare(path.size() - s.size(), s.size(), s) == 0;
  };
  return endsWith(".h5") || endsWith(".hdf5");
}

std::unique_ptr<MessageSource> openSource(const std::string& from, const SourceOptions& options) {
  if (isHdf5Path(from) || from.ends_with(".h5.partial"))
    return std::make_unique<SnapshotFileReader>(from, options.topics,
                                                ReplayOptions{options.resumeAt, options.acceptPartial, options.log});
  return std::make_unique<Subscriber>(from, options);
}

}  // namespace fbmr
