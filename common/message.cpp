#include "common/message.h"

#include <algorithm>
#include <cstring>
#include <limits>

#include "common/errors.h"

namespace fbmr {

std::string_view topicName(Topic t) noexcept {
  switch (t) {
    case Topic::frame:
      return "frame";
    case Topic::mr:
      return "mr";
    case Topic::end:
      return "end";
    case Topic::checkpoint:
      return "checkpoint";
  }
  return "unknown";
}

std::uint32_t fieldsOf(const SnapshotView& v) noexcept {
  return (v.position.empty() ? 0u : fieldPosition) | (v.velocity.empty() ? 0u : fieldVelocity) |
         (v.radius.empty() ? 0u : fieldRadius);
}

namespace {

std::string describe(const std::string& origin, const MessageHeader& h) {
  return origin + ": " + std::string(topicName(static_cast<Topic>(h.topic))) + " message #" +
         std::to_string(h.sequence);
}

// The part's size is compared in doubles, never the header's count in bytes: a count that an
// untrusted header sets near 2^64 / 24 must not wrap around to the size of a small part.
void copyArray(std::span<const std::byte> part, std::size_t expectedDoubles, const char* field,
               const std::string& where, std::vector<double>& out) {
  if (part.size() % sizeof(double) != 0 || part.size() / sizeof(double) != expectedDoubles) {
    const bool fitsInBytes = expectedDoubles <= std::numeric_limits<std::size_t>::max() / sizeof(double);
    throw ProtocolError(where + ": " + field + " part has " + std::to_string(part.size()) + " bytes, expected " +
                        (fitsInBytes ? std::to_string(expectedDoubles * sizeof(double))
                                     : std::to_string(expectedDoubles) + " doubles"));
  }
  out.resize(expectedDoubles);
  std::memcpy(out.data(), part.data(), part.size());
}

}  // namespace

void decodeMessage(const std::vector<std::span<const std::byte>>& parts, const std::string& origin, Snapshot& out) {
  if (parts.size() < 2)
    throw ProtocolError(origin + ": malformed message with " + std::to_string(parts.size()) +
                        " part(s), expected topic and header");
  if (parts[1].size() != sizeof(MessageHeader))
    throw ProtocolError(origin + ": malformed message header of " + std::to_string(parts[1].size()) +
                        " bytes, expected " + std::to_string(sizeof(MessageHeader)));
  MessageHeader h;
  std::memcpy(&h, parts[1].data(), sizeof h);
  if (h.magic != c_messageMagic) throw ProtocolError(origin + ": not a fluidbed-mr message (bad magic)");
  if (h.version != c_messageVersion)
    throw ProtocolError(origin + ": message format version " + std::to_string(h.version) +
                        " is not supported (this build reads version " + std::to_string(c_messageVersion) + ")");
  const auto topic = static_cast<Topic>(h.topic);
  const std::string_view topicText(reinterpret_cast<const char*>(parts[0].data()), parts[0].size());
  if (topicName(topic) == "unknown" || topicText != topicName(topic))
    throw ProtocolError(origin + ": topic '" + std::string(topicText) + "' does not match header topic " +
                        std::to_string(h.topic));
  const std::string where = describe(origin, h);
  out.header = h;
  out.position.clear();
  out.velocity.clear();
  out.radius.clear();
  out.endReason.clear();
  out.totals = {};
  out.checkpoint = {};

  if (topic == Topic::checkpoint) {
    if (parts.size() != 3 || parts[2].size() != sizeof(CheckpointBody) || h.fields != 0)
      throw ProtocolError(where + ": malformed checkpoint message (" + std::to_string(parts.size()) +
                          " parts, expected 3 with a body of " + std::to_string(sizeof(CheckpointBody)) + " bytes)");
    std::memcpy(&out.checkpoint, parts[2].data(), sizeof(CheckpointBody));
    if (out.checkpoint.next.checkpoints != h.sequence + 1)
      throw ProtocolError(where + ": its body counts " + std::to_string(out.checkpoint.next.checkpoints) +
                          " checkpoints, its sequence number implies " + std::to_string(h.sequence + 1));
    return;
  }
  if (topic == Topic::end) {
    if (parts.size() != 4 || parts[2].size() != sizeof(EndTotals))
      throw ProtocolError(where + ": malformed end message");
    std::memcpy(&out.totals, parts[2].data(), sizeof(EndTotals));
    out.endReason.assign(reinterpret_cast<const char*>(parts[3].data()), parts[3].size());
    return;
  }
  if (h.fields & ~(fieldPosition | fieldVelocity | fieldRadius))
    throw ProtocolError(where + ": unknown field bits " + std::to_string(h.fields));
  const std::size_t expectedParts = 2 + std::popcount(h.fields);
  if (parts.size() != expectedParts)
    throw ProtocolError(where + ": has " + std::to_string(parts.size()) + " parts, header announces " +
                        std::to_string(expectedParts));
  const std::size_t n = h.particleCount;
  if (n > std::numeric_limits<std::size_t>::max() / 3)
    throw ProtocolError(where + ": header claims " + std::to_string(n) + " particles, more than any message holds");
  std::size_t next = 2;
  if (h.fields & fieldPosition) copyArray(parts[next++], 3 * n, "position", where, out.position);
  if (h.fields & fieldVelocity) copyArray(parts[next++], 3 * n, "velocity", where, out.velocity);
  if (h.fields & fieldRadius) copyArray(parts[next++], n, "radius", where, out.radius);
  if (topic == Topic::mr && (h.samplesPerWindow == 0 || h.sampleIndex >= h.samplesPerWindow))
    throw ProtocolError(where + ": sample index " + std::to_string(h.sampleIndex) + " outside a window of " +
                        std::to_string(h.samplesPerWindow) + " samples");
}

StreamChecker::StreamChecker(std::string origin, std::vector<Topic> subscribed)
    : origin_(std::move(origin)), subscribed_(std::move(subscribed)) {}

std::uint64_t StreamChecker::seen(Topic t) const noexcept { return next_[static_cast<int>(t)]; }

bool StreamChecker::wants(Topic t) const {
  return std::find(subscribed_.begin(), subscribed_.end(), t) != subscribed_.end();
}

void StreamChecker::resumeAt(const StreamPosition& next) {
  next_[static_cast<int>(Topic::frame)] = next.frames;
  next_[static_cast<int>(Topic::mr)] = next.mrSamples;
  next_[static_cast<int>(Topic::checkpoint)] = next.checkpoints;
  mrWindowsSeen_ = next.mrWindows;
  resumed_ = true;
}

void StreamChecker::checkSequence(const Snapshot& s) const {
  const Topic t = s.topic();
  const std::uint64_t expected = next_[static_cast<int>(t)];
  if (s.header.sequence == expected) return;
  const std::string what = s.header.sequence > expected ? "gap: messages " + std::to_string(expected) + ".." +
                                                              std::to_string(s.header.sequence - 1) + " never arrived"
                                                        : "out of order (expected #" + std::to_string(expected) + ")";
  std::string hint;
  if (resumed_ && t != Topic::end)
    hint = " (the restarted state continues the stream at #" + std::to_string(expected) +
           ": restart the publisher from the checkpoint that state was saved at)";
  else if (expected == 0)
    hint = " (subscriber joined late? start the publisher with --wait N)";
  throw ProtocolError(origin_ + ": " + std::string(topicName(t)) + " message #" + std::to_string(s.header.sequence) +
                      ": " + what + hint);
}

// A checkpoint message says how many messages of each topic came before it: every subscribed
// topic must agree with what arrived, or the saved state would not be the stream's.
void StreamChecker::checkCheckpoint(const Snapshot& s) const {
  const StreamPosition& p = s.checkpoint.next;
  auto mismatch = [&](const char* what, std::uint64_t said, std::uint64_t got) {
    throw ProtocolError(origin_ + ": checkpoint message #" + std::to_string(s.header.sequence) + " follows " +
                        std::to_string(said) + " " + what + ", received " + std::to_string(got));
  };
  if (wants(Topic::frame) && p.frames != seen(Topic::frame)) mismatch("frames", p.frames, seen(Topic::frame));
  if (wants(Topic::mr) && p.mrSamples != seen(Topic::mr)) mismatch("mr samples", p.mrSamples, seen(Topic::mr));
  if (wants(Topic::mr) && p.mrWindows != mrWindowsSeen_) mismatch("mr windows", p.mrWindows, mrWindowsSeen_);
}

bool StreamChecker::accept(const Snapshot& s) {
  const Topic t = s.topic();
  checkSequence(s);
  if (t == Topic::checkpoint) checkCheckpoint(s);
  ++next_[static_cast<int>(t)];
  if (t == Topic::mr && s.header.sampleIndex + 1 == s.header.samplesPerWindow) ++mrWindowsSeen_;
  if (t != Topic::end) return false;

  if (s.totals.status != static_cast<std::uint32_t>(EndStatus::complete))
    throw ProtocolError(origin_ + ": publisher aborted: " + s.endReason);
  if (wants(Topic::frame) && s.totals.frames != seen(Topic::frame))
    throw ProtocolError(origin_ + ": end message reports " + std::to_string(s.totals.frames) + " frames, received " +
                        std::to_string(seen(Topic::frame)));
  if (wants(Topic::mr) && (s.totals.mrSamples != seen(Topic::mr) || s.totals.mrWindows != mrWindowsSeen_))
    throw ProtocolError(origin_ + ": end message reports " + std::to_string(s.totals.mrSamples) + " mr samples in " +
                        std::to_string(s.totals.mrWindows) + " windows, received " + std::to_string(seen(Topic::mr)) +
                        " in " + std::to_string(mrWindowsSeen_));
  return true;
}

}  // namespace fbmr
