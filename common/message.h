// Stream messages (docs/stream.md): one header layout, defined once, checked
// for size and layout at compile time, decoded in one function that rejects unknown versions.
//
// A message is multipart: [topic text][MessageHeader][one contiguous array per field], fields
// in the order of FieldBits. An `end` message is [topic]["end" header][EndTotals][reason text];
// a `checkpoint` message is [topic][header][CheckpointBody] (docs/stream.md, "Checkpoints").
// Arrays are little-endian float64: position and velocity as N x 3 (x, y, z interleaved, m and
// m/s), radius as N (m).
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace fbmr {

static_assert(std::endian::native == std::endian::little, "the wire format is little-endian");

enum class Topic : std::uint16_t { frame = 1, mr = 2, end = 3, checkpoint = 4 };
inline constexpr int c_topicSlots = 5;  // Topic values index arrays of this size

std::string_view topicName(Topic t) noexcept;  // "frame", "mr", "end", "checkpoint"

enum FieldBits : std::uint32_t { fieldPosition = 1u, fieldVelocity = 2u, fieldRadius = 4u };

inline constexpr std::uint32_t c_messageMagic = 0x524D4246u;  // "FBMR" in little-endian bytes
// Version 2 added the checkpoint topic: a version-1 reader would not know what it is.
inline constexpr std::uint16_t c_messageVersion = 2;

struct MessageHeader {
  std::uint32_t magic = c_messageMagic;
  std::uint16_t version = c_messageVersion;
  std::uint16_t topic = 0;     // Topic
  std::uint64_t sequence = 0;  // per topic, consecutive from 0
  double time_s = 0.0;         // simulated time of this snapshot
  std::uint64_t particleCount = 0;
  std::uint32_t fields = 0;            // FieldBits present after the header
  std::uint32_t windowIndex = 0;       // mr: excitation number, from 0
  std::uint32_t sampleIndex = 0;       // mr: sample within the window, from 0
  std::uint32_t samplesPerWindow = 0;  // mr: samples in every window
  double windowStart_s = 0.0;          // mr: time of the excitation
  double sampleInterval_s = 0.0;       // mr: time between samples
};
static_assert(sizeof(MessageHeader) == 64, "header layout is part of the wire format");
static_assert(offsetof(MessageHeader, sequence) == 8 && offsetof(MessageHeader, time_s) == 16 &&
                  offsetof(MessageHeader, fields) == 32 && offsetof(MessageHeader, windowStart_s) == 48,
              "header layout is part of the wire format");

enum class EndStatus : std::uint32_t { complete = 0, aborted = 1 };

// Body of the `end` message: what the publisher sent, so subscribers can verify they saw it all.
struct EndTotals {
  std::uint64_t frames = 0;     // frame messages sent
  std::uint64_t mrSamples = 0;  // mr messages sent
  std::uint64_t mrWindows = 0;  // complete excitation windows sent
  std::uint32_t status = 0;     // EndStatus
  std::uint32_t reserved = 0;
};
static_assert(sizeof(EndTotals) == 32, "end body layout is part of the wire format");

// Where a stream stands: the next sequence number of every topic, i.e. how many messages of it
// were sent before this point; checkpoints counts the checkpoint message at this point too.
struct StreamPosition {
  std::uint64_t frames = 0;
  std::uint64_t mrSamples = 0;
  std::uint64_t mrWindows = 0;  // complete windows among the mr samples
  std::uint64_t checkpoints = 0;
  bool operator==(const StreamPosition&) const = default;
};

// Body of the `checkpoint` message: the publisher has saved its state, and the stream resumed
// from that state continues at `next`. It is sent between mr windows, never inside one, so a
// subscriber's state there is its accumulators only. Its header's sequence is next.checkpoints - 1.
struct CheckpointBody {
  StreamPosition next;
  std::uint64_t step = 0;  // the publisher's time step (DEM); 0 for analytic motion
  std::uint64_t reserved = 0;
};
static_assert(sizeof(CheckpointBody) == 48, "checkpoint body layout is part of the wire format");

// A borrowed view of one message, as produced by a stage (no copies of the arrays).
struct SnapshotView {
  MessageHeader header;
  std::span<const double> position;  // 3N or empty
  std::span<const double> velocity;  // 3N or empty
  std::span<const double> radius;    // N or empty
  EndTotals totals;                  // end only
  std::string_view endReason;        // end only
  CheckpointBody checkpoint;         // checkpoint only
};

// An owned, decoded message, as received by a subscriber or read back from a recording.
struct Snapshot {
  MessageHeader header;
  std::vector<double> position;
  std::vector<double> velocity;
  std::vector<double> radius;
  EndTotals totals;
  std::string endReason;
  CheckpointBody checkpoint;

  Topic topic() const noexcept { return static_cast<Topic>(header.topic); }
  SnapshotView view() const noexcept { return {header, position, velocity, radius, totals, endReason, checkpoint}; }
};

// The field bits implied by which arrays of a view are non-empty.
std::uint32_t fieldsOf(const SnapshotView& v) noexcept;

// Decodes the parts of one multipart message into out. Throws ProtocolError naming `origin`,
// the topic and sequence, and what is wrong: wrong magic, unknown version, topic text that does
// not match the header, missing or wrongly sized parts.
void decodeMessage(const std::vector<std::span<const std::byte>>& parts, const std::string& origin, Snapshot& out);

// Checks the order and completeness of a stream of decoded messages, live or replayed:
// per-topic sequence numbers must run 0, 1, 2, ... with no gap, and the end message's totals must
// match what was seen for every subscribed topic, and so must a checkpoint message's position.
// Throws ProtocolError naming `origin`.
class StreamChecker {
 public:
  StreamChecker(std::string origin, std::vector<Topic> subscribed);
  // A subscriber restarted from a saved state: the stream must continue exactly at `next` (the
  // position of the checkpoint the state was saved at); anything else is a gap or out of order.
  void resumeAt(const StreamPosition& next);
  // Returns true if the message is the (verified, complete) end of the stream.
  bool accept(const Snapshot& s);
  std::uint64_t seen(Topic t) const noexcept;

 private:
  void checkSequence(const Snapshot& s) const;
  void checkCheckpoint(const Snapshot& s) const;
  bool wants(Topic t) const;

  std::string origin_;
  std::vector<Topic> subscribed_;
  std::uint64_t next_[c_topicSlots] = {};
  std::uint64_t mrWindowsSeen_ = 0;
  bool resumed_ = false;
};

}  // namespace fbmr
