// Where messages go and where they come from, without saying how: a live ZeroMQ stream
// (common/transport.h) or an HDF5 recording (common/snapshot_file.h). Stages see only these.
#pragma once

#include <cxxopts.hpp>

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/message.h"

namespace fbmr {

// Receives the messages a stage produces, in order, the end message last.
class MessageSink {
 public:
  virtual ~MessageSink() = default;
  virtual void write(const SnapshotView& message) = 0;
};

// Yields messages in order. next() returns false once the end message has arrived and the
// totals it carries have been verified (StreamChecker); any gap, malformed message, timeout or
// vanished publisher is a ProtocolError, a bad file an IoError.
class MessageSource {
 public:
  virtual ~MessageSource() = default;
  virtual bool next(Snapshot& out) = 0;
  virtual std::string describe() const = 0;
};

// Numbers a stage's messages per topic, keeps the totals, and hands each message to every sink.
class OutgoingStream {
 public:
  void addSink(MessageSink* sink) { sinks_.push_back(sink); }
  // Fills magic, version, topic and sequence into the view's header, then writes it everywhere.
  void emit(Topic topic, SnapshotView message);
  // Numbers the message as emit does and sends it nowhere: for a message no sink would take, so
  // that the sequence numbers and totals stay those of a stream that sent it.
  void skip(Topic topic, SnapshotView message);
  // Sends the end message with the totals so far.
  void finish(EndStatus status, const std::string& reason);
  const EndTotals& totals() const noexcept { return totals_; }

  // Where the stream stands now, and where it will stand after the next checkpoint message (the
  // position a publisher stores in its own checkpoint before it sends that message).
  StreamPosition position() const noexcept;
  StreamPosition positionAfterCheckpoint() const noexcept;
  // Sends a checkpoint message at simulated time time_s (a DEM run's step): see CheckpointBody.
  void emitCheckpoint(double time_s, std::uint64_t step);
  // A restarted publisher: numbering continues from a checkpoint's position, so the stream is the
  // uninterrupted stream's tail.
  void resumeAt(const StreamPosition& next);
  // True between the first and the last sample of an mr window (no checkpoint may fall there).
  bool insideMrWindow() const noexcept { return insideMrWindow_; }

 private:
  std::vector<MessageSink*> sinks_;
  void number(Topic topic, MessageHeader& header);
  EndTotals totals_;
  std::uint64_t endSent_ = 0;
  std::uint64_t checkpoints_ = 0;
  bool insideMrWindow_ = false;
};

struct SourceOptions {
  std::vector<Topic> topics;  // topics wanted (end is always added)
  double timeout_s = 600.0;   // live streams: longest silence before giving up (a dead
                              // publisher is reported at once, see Subscriber)
  // Live streams: receives one line once the subscription is made (the stage is then ready
  // for the stream, and stops cleanly on a signal), so users and tests can follow it.
  std::function<void(const std::string&)> log;
  // A stage restarted from a saved state: the stream must continue at this position (a
  // recording is replayed from it).
  std::optional<StreamPosition> resumeAt;
  // Recordings: replay one cut short (common/snapshot_file.h) instead of refusing it.
  bool acceptPartial = false;
  // Live streams: the study's key directory (CURVE; required for tcp://, common/stream_keys.h).
  std::string keysDir;
  // Live streams: the largest message part accepted (ZMQ_MAXMSGSIZE; 0: no limit). ZeroMQ drops
  // the connection on a bigger part before allocating it.
  std::int64_t maxPartBytes = 0;
};

// --keys DIR: the study's stream keys, for a stage that publishes or subscribes.
void addStreamKeysOption(cxxopts::Options& options);
std::string streamKeysDir(const cxxopts::ParseResult& args);
// The part limit for a stream of particleCount particles: its largest part, a 3N float64 array,
// twice over, plus 64 KiB for the header and small parts.
std::int64_t streamPartLimitBytes(std::uint64_t particleCount);

// --accept-partial, for a stage that replays recordings (sets SourceOptions::acceptPartial).
void addAcceptPartialOption(cxxopts::Options& options);

// Opens FROM: a file ending in .h5 / .hdf5 is replayed; anything else (tcp://, ipc://) is a
// live stream subscribed to.
std::unique_ptr<MessageSource> openSource(const std::string& from, const SourceOptions& options);

bool isHdf5Path(const std::string& path);

}  // namespace fbmr
