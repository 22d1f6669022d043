// Unit tests of common/message.cpp: decoding multipart messages (built by hand as
// Publisher::write lays them out) and the per-topic order checks of StreamChecker.
#include "common/message.h"
#include "tests/support/expect_message.h"

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "common/errors.h"

namespace fbmr {
namespace {

using testing::expectContains;

using Part = std::vector<std::byte>;

Part bytesOf(const void* data, std::size_t size) {
  Part p(size);
  if (size) std::memcpy(p.data(), data, size);
  return p;
}

// The parts Publisher::write sends: topic text, header, then one array per present field
// (end: topic, header, totals, reason).
std::vector<Part> encode(const SnapshotView& m) {
  std::vector<Part> parts;
  const std::string_view topic = topicName(static_cast<Topic>(m.header.topic));
  parts.push_back(bytesOf(topic.data(), topic.size()));
  parts.push_back(bytesOf(&m.header, sizeof m.header));
  if (static_cast<Topic>(m.header.topic) == Topic::end) {
    parts.push_back(bytesOf(&m.totals, sizeof m.totals));
    parts.push_back(bytesOf(m.endReason.data(), m.endReason.size()));
    return parts;
  }
  if (static_cast<Topic>(m.header.topic) == Topic::checkpoint) {
    parts.push_back(bytesOf(&m.checkpoint, sizeof m.checkpoint));
    return parts;
  }
  for (auto a : {m.position, m.velocity, m.radius})
    if (!a.empty()) parts.push_back(bytesOf(a.data(), a.size_bytes()));
  return parts;
}

std::vector<std::span<const std::byte>> spans(const std::vector<Part>& parts) { return {parts.begin(), parts.end()}; }

struct Sample {
  std::vector<double> position{0.001, -0.002, 0.003, 0.004, 0.005, -0.006};
  std::vector<double> velocity{0.1, 0.2, 0.3, -0.4, -0.5, -0.6};
  std::vector<double> radius{6e-4, 5.5e-4};

  SnapshotView frame(std::uint64_t sequence) const {
    SnapshotView v{};
    v.header.topic = static_cast<std::uint16_t>(Topic::frame);
    v.header.sequence = sequence;
    v.header.time_s = 0.5 + 0.01 * sequence;
    v.header.particleCount = 2;
    v.position = position;
    v.velocity = velocity;
    v.radius = radius;
    v.header.fields = fieldsOf(v);
    return v;
  }
  SnapshotView mr(std::uint32_t window, std::uint32_t sample, std::uint32_t perWindow) const {
    SnapshotView v{};
    v.header.topic = static_cast<std::uint16_t>(Topic::mr);
    v.header.sequence = window * perWindow + sample;
    v.header.particleCount = 2;
    v.header.windowIndex = window;
    v.header.sampleIndex = sample;
    v.header.samplesPerWindow = perWindow;
    v.header.windowStart_s = 0.01 * window;
    v.header.sampleInterval_s = 1e-5;
    v.header.time_s = v.header.windowStart_s + sample * 1e-5;
    v.position = position;
    if (sample == 0) v.velocity = velocity;
    v.header.fields = fieldsOf(v);
    return v;
  }
};

std::string decodeError(const std::vector<Part>& parts) {
  Snapshot out;
  try {
    decodeMessage(spans(parts), "tcp://test:1", out);
  } catch (const ProtocolError& e) {
    return e.what();
  }
  return "";
}

TEST(MessageHeader, FieldsOfReflectsNonEmptyArrays) {
  Sample s;
  EXPECT_EQ(fieldsOf(s.frame(0)), fieldPosition | fieldVelocity | fieldRadius);
  EXPECT_EQ(fieldsOf(s.mr(0, 1, 3)), static_cast<std::uint32_t>(fieldPosition));
  EXPECT_EQ(topicName(Topic::frame), "frame");
  EXPECT_EQ(topicName(Topic::mr), "mr");
  EXPECT_EQ(topicName(Topic::end), "end");
}

TEST(DecodeMessage, FrameRoundTrip) {
  Sample s;
  const SnapshotView sent = s.frame(7);
  Snapshot out;
  decodeMessage(spans(encode(sent)), "test", out);
  EXPECT_EQ(out.topic(), Topic::frame);
  EXPECT_EQ(std::memcmp(&out.header, &sent.header, sizeof(MessageHeader)), 0) << "header bytes differ";
  EXPECT_EQ(out.position, s.position);
  EXPECT_EQ(out.velocity, s.velocity);
  EXPECT_EQ(out.radius, s.radius);
}

TEST(DecodeMessage, MrRoundTripWithPositionOnly) {
  Sample s;
  Snapshot out;
  out.velocity = {9.0};  // stale content must be cleared
  decodeMessage(spans(encode(s.mr(2, 5, 339))), "test", out);
  EXPECT_EQ(out.topic(), Topic::mr);
  EXPECT_EQ(out.header.windowIndex, 2u);
  EXPECT_EQ(out.header.sampleIndex, 5u);
  EXPECT_EQ(out.header.samplesPerWindow, 339u);
  EXPECT_EQ(out.header.sampleInterval_s, 1e-5);
  EXPECT_EQ(out.position, s.position);
  EXPECT_TRUE(out.velocity.empty());
  EXPECT_TRUE(out.radius.empty());
}

TEST(DecodeMessage, EndRoundTrip) {
  SnapshotView end{};
  end.header.topic = static_cast<std::uint16_t>(Topic::end);
  end.totals = {12, 678, 2, static_cast<std::uint32_t>(EndStatus::complete), 0};
  end.endReason = "finished";
  Snapshot out;
  decodeMessage(spans(encode(end)), "test", out);
  EXPECT_EQ(out.topic(), Topic::end);
  EXPECT_EQ(out.totals.frames, 12u);
  EXPECT_EQ(out.totals.mrSamples, 678u);
  EXPECT_EQ(out.totals.mrWindows, 2u);
  EXPECT_EQ(out.totals.status, 0u);
  EXPECT_EQ(out.endReason, "finished");
}

TEST(DecodeMessage, RejectsBadMagic) {
  Sample s;
  SnapshotView v = s.frame(0);
  v.header.magic = 0x12345678u;
  expectContains(decodeError(encode(v)), {"tcp://test:1", "bad magic"});
}

TEST(DecodeMessage, RejectsVersion1) {
  Sample s;
  SnapshotView v = s.frame(0);
  v.header.version = 1;  // before the checkpoint topic
  expectContains(decodeError(encode(v)), {"tcp://test:1", "version 1 is not supported", "reads version 2"});
}

TEST(DecodeMessage, RejectsTopicTextMismatch) {
  Sample s;
  auto parts = encode(s.frame(0));
  const std::string wrong = "mr";
  parts[0] = bytesOf(wrong.data(), wrong.size());
  expectContains(decodeError(parts), {"topic 'mr' does not match header topic 1"});
  SnapshotView v = s.frame(0);
  v.header.topic = 9;
  auto unknown = encode(v);
  expectContains(decodeError(unknown), {"does not match header topic 9"});
}

TEST(DecodeMessage, RejectsWrongPartCount) {
  Sample s;
  auto parts = encode(s.frame(3));
  parts.pop_back();  // radius missing
  expectContains(decodeError(parts), {"frame message #3", "has 4 parts, header announces 5"});
  auto tooMany = encode(s.frame(3));
  tooMany.push_back(tooMany.back());
  expectContains(decodeError(tooMany), {"has 6 parts, header announces 5"});
  expectContains(decodeError({tooMany[0]}), {"1 part(s)"});
  auto end = encode([] {
    SnapshotView e{};
    e.header.topic = static_cast<std::uint16_t>(Topic::end);
    return e;
  }());
  end.pop_back();
  expectContains(decodeError(end), {"malformed end message"});
}

TEST(DecodeMessage, RejectsWrongHeaderSize) {
  Sample s;
  auto parts = encode(s.frame(0));
  parts[1].resize(60);
  expectContains(decodeError(parts), {"header of 60 bytes, expected 64"});
}

TEST(DecodeMessage, RejectsWrongArrayByteSize) {
  Sample s;
  auto parts = encode(s.frame(4));
  parts[3].resize(parts[3].size() - 8);  // velocity one double short
  expectContains(decodeError(parts), {"frame message #4", "velocity part has 40 bytes, expected 48"});
  auto radius = encode(s.frame(4));
  radius[4].resize(24);
  expectContains(decodeError(radius), {"radius part has 24 bytes, expected 16"});
}

// 24 (2^61 + 1) wraps around to 24 in 64 bits: the count must not pass for a 24-byte part.
TEST(DecodeMessage, RejectsACountWhoseByteSizeWrapsAround) {
  Sample s;
  SnapshotView v = s.mr(0, 1, 339);  // position only
  v.header.particleCount = (std::uint64_t{1} << 61) + 1;
  v.position = std::span<const double>(s.position.data(), 3);
  expectContains(decodeError(encode(v)), {"position part has 24 bytes, expected 6917529027641081859 doubles"});
  v.header.particleCount = std::uint64_t{1} << 63;
  expectContains(decodeError(encode(v)), {"header claims 9223372036854775808 particles"});
}

TEST(DecodeMessage, RejectsUnknownFieldBits) {
  Sample s;
  SnapshotView v = s.frame(0);
  v.header.fields |= 8u;
  expectContains(decodeError(encode(v)), {"unknown field bits 15"});
}

TEST(DecodeMessage, RejectsSampleIndexOutsideWindow) {
  Sample s;
  SnapshotView v = s.mr(0, 1, 3);
  v.header.sampleIndex = 3;  // == samplesPerWindow
  expectContains(decodeError(encode(v)), {"sample index 3 outside a window of 3 samples"});
  v.header.sampleIndex = 4;
  expectContains(decodeError(encode(v)), {"sample index 4 outside a window of 3 samples"});
  v.header.sampleIndex = 0;
  v.header.samplesPerWindow = 0;
  expectContains(decodeError(encode(v)), {"outside a window of 0 samples"});
  v.header.sampleIndex = 2;
  v.header.samplesPerWindow = 3;
  EXPECT_EQ(decodeError(encode(v)), "") << "the last sample of a window is valid";
}

// ---- StreamChecker ------------------------------------------------------------------------

Snapshot snapshotOf(Topic t, std::uint64_t sequence) {
  Snapshot s;
  s.header.topic = static_cast<std::uint16_t>(t);
  s.header.sequence = sequence;
  return s;
}

Snapshot mrSample(std::uint64_t sequence, std::uint32_t sample, std::uint32_t perWindow) {
  Snapshot s = snapshotOf(Topic::mr, sequence);
  s.header.sampleIndex = sample;
  s.header.samplesPerWindow = perWindow;
  return s;
}

Snapshot endOf(std::uint64_t frames, std::uint64_t mrSamples, std::uint64_t mrWindows,
               EndStatus status = EndStatus::complete, std::string reason = "") {
  Snapshot s = snapshotOf(Topic::end, 0);
  s.totals = {frames, mrSamples, mrWindows, static_cast<std::uint32_t>(status), 0};
  s.endReason = std::move(reason);
  return s;
}

std::string acceptError(StreamChecker& c, const Snapshot& s) {
  try {
    c.accept(s);
  } catch (const ProtocolError& e) {
    return e.what();
  }
  return "";
}

TEST(StreamChecker, CompleteStreamIsAccepted) {
  StreamChecker c("ipc://x", {Topic::frame, Topic::mr, Topic::end});
  EXPECT_FALSE(c.accept(snapshotOf(Topic::frame, 0)));
  EXPECT_FALSE(c.accept(mrSample(0, 0, 2)));
  EXPECT_FALSE(c.accept(mrSample(1, 1, 2)));
  EXPECT_FALSE(c.accept(snapshotOf(Topic::frame, 1)));
  EXPECT_FALSE(c.accept(mrSample(2, 0, 2)));
  EXPECT_FALSE(c.accept(mrSample(3, 1, 2)));
  EXPECT_EQ(c.seen(Topic::frame), 2u);
  EXPECT_EQ(c.seen(Topic::mr), 4u);
  EXPECT_TRUE(c.accept(endOf(2, 4, 2)));
}

TEST(StreamChecker, GapNamesTheMissingRange) {
  StreamChecker c("ipc://x", {Topic::frame});
  c.accept(snapshotOf(Topic::frame, 0));
  c.accept(snapshotOf(Topic::frame, 1));
  expectContains(acceptError(c, snapshotOf(Topic::frame, 5)),
                 {"ipc://x", "frame message #5", "gap: messages 2..4 never arrived"});
}

TEST(StreamChecker, GapAtTheStartSuggestsWait) {
  StreamChecker c("ipc://x", {Topic::frame});
  expectContains(acceptError(c, snapshotOf(Topic::frame, 3)), {"gap: messages 0..2 never arrived", "--wait N"});
}

TEST(StreamChecker, SequencesArePerTopic) {
  StreamChecker c("ipc://x", {Topic::frame, Topic::mr});
  c.accept(snapshotOf(Topic::frame, 0));
  EXPECT_EQ(acceptError(c, mrSample(0, 0, 3)), "") << "mr numbering starts at 0 on its own";
  expectContains(acceptError(c, mrSample(2, 2, 3)), {"mr message #2", "gap: messages 1..1 never arrived"});
}

TEST(StreamChecker, OutOfOrderIsRejected) {
  StreamChecker c("ipc://x", {Topic::frame});
  c.accept(snapshotOf(Topic::frame, 0));
  c.accept(snapshotOf(Topic::frame, 1));
  c.accept(snapshotOf(Topic::frame, 2));
  expectContains(acceptError(c, snapshotOf(Topic::frame, 1)), {"frame message #1", "out of order (expected #3)"});
}

TEST(StreamChecker, EndFrameTotalsMismatch) {
  StreamChecker c("ipc://x", {Topic::frame});
  c.accept(snapshotOf(Topic::frame, 0));
  c.accept(snapshotOf(Topic::frame, 1));
  expectContains(acceptError(c, endOf(3, 0, 0)), {"ipc://x", "end message reports 3 frames, received 2"});
}

TEST(StreamChecker, EndMrTotalsMismatch) {
  StreamChecker c("ipc://x", {Topic::mr});
  c.accept(mrSample(0, 0, 2));
  c.accept(mrSample(1, 1, 2));
  expectContains(acceptError(c, endOf(0, 2, 2)), {"end message reports 2 mr samples in 2 windows, received 2 in 1"});
}

TEST(StreamChecker, UnsubscribedTopicsAreNotChecked) {
  StreamChecker c("ipc://x", {Topic::mr});
  EXPECT_TRUE(c.accept(endOf(99, 0, 0))) << "frames were not subscribed, their total is not checked";
}

TEST(StreamChecker, AbortedEndIsAnError) {
  StreamChecker c("ipc://x", {Topic::frame});
  c.accept(snapshotOf(Topic::frame, 0));
  expectContains(acceptError(c, endOf(1, 0, 0, EndStatus::aborted, "instability at t = 0.3 s")),
                 {"ipc://x", "publisher aborted: instability at t = 0.3 s"});
}

}  // namespace
}  // namespace fbmr

namespace fbmr {
namespace {

SnapshotView checkpointMessage(StreamPosition next, double time_s = 0.25) {
  SnapshotView v{};
  v.header.topic = static_cast<std::uint16_t>(Topic::checkpoint);
  v.header.sequence = next.checkpoints - 1;
  v.header.time_s = time_s;
  v.checkpoint.next = next;
  v.checkpoint.step = 200000;
  return v;
}

Snapshot decoded(const SnapshotView& v) {
  Snapshot out;
  decodeMessage(spans(encode(v)), "test", out);
  return out;
}

TEST(DecodeMessage, CheckpointRoundTrip) {
  const StreamPosition next{25, 3390, 10, 2};
  const Snapshot out = decoded(checkpointMessage(next));
  EXPECT_EQ(out.topic(), Topic::checkpoint);
  EXPECT_EQ(topicName(Topic::checkpoint), "checkpoint");
  EXPECT_EQ(out.header.sequence, 1u);
  EXPECT_EQ(out.header.time_s, 0.25);
  EXPECT_EQ(out.checkpoint.next, next);
  EXPECT_EQ(out.checkpoint.step, 200000u);
}

TEST(DecodeMessage, RejectsMalformedCheckpoints) {
  const SnapshotView v = checkpointMessage({25, 3390, 10, 2});
  auto shortBody = encode(v);
  shortBody[2].resize(40);
  expectContains(decodeError(shortBody), {"checkpoint message #1", "malformed checkpoint message", "48 bytes"});
  auto extra = encode(v);
  extra.push_back(extra.back());
  expectContains(decodeError(extra), {"malformed checkpoint message (4 parts"});
  SnapshotView wrongCount = v;
  wrongCount.header.sequence = 4;  // the body says it is the 2nd checkpoint
  expectContains(decodeError(encode(wrongCount)), {"checkpoint message #4", "counts 2 checkpoints", "implies 5"});
}

// A subscriber restarted from a state saved at a checkpoint accepts exactly the stream's tail.
TEST(StreamChecker, ResumedStreamMustContinueAtTheSavedPosition) {
  Sample s;
  const StreamPosition at{3, 6, 2, 1};  // 3 frames, 2 windows of 3 samples, 1 checkpoint sent
  StreamChecker checker("ipc://x", {Topic::frame, Topic::mr, Topic::checkpoint, Topic::end});
  checker.resumeAt(at);
  EXPECT_FALSE(checker.accept(decoded(s.frame(3))));
  for (std::uint32_t k = 0; k < 3; ++k) EXPECT_FALSE(checker.accept(decoded(s.mr(2, k, 3))));
  EXPECT_FALSE(checker.accept(decoded(checkpointMessage({4, 9, 3, 2}))));
  SnapshotView end{};
  end.header.topic = static_cast<std::uint16_t>(Topic::end);
  end.totals = {4, 9, 3, static_cast<std::uint32_t>(EndStatus::complete), 0};
  EXPECT_TRUE(checker.accept(decoded(end))) << "the end's totals count the messages before the restart too";

  StreamChecker gap("ipc://x", {Topic::frame, Topic::end});
  gap.resumeAt(at);
  try {
    gap.accept(decoded(s.frame(5)));
    FAIL() << "a gap after the saved position must be refused";
  } catch (const ProtocolError& e) {
    expectContains(e.what(), {"frame message #5", "gap: messages 3..4 never arrived", "continues the stream at #3"});
  }
  StreamChecker startsOver("ipc://x", {Topic::frame, Topic::end});
  startsOver.resumeAt(at);
  try {
    startsOver.accept(decoded(s.frame(0)));
    FAIL() << "a stream that starts over must be refused";
  } catch (const ProtocolError& e) {
    expectContains(e.what(), {"frame message #0", "out of order (expected #3)", "restart the publisher"});
  }
}

TEST(StreamChecker, CheckpointPositionMustMatchWhatArrived) {
  Sample s;
  StreamChecker checker("ipc://x", {Topic::frame, Topic::checkpoint, Topic::end});
  EXPECT_FALSE(checker.accept(decoded(s.frame(0))));
  EXPECT_FALSE(checker.accept(decoded(checkpointMessage({1, 500, 1, 1}))))
      << "mr counts do not concern a frame subscriber";
  EXPECT_FALSE(checker.accept(decoded(s.frame(1))));
  try {
    checker.accept(decoded(checkpointMessage({3, 500, 1, 2})));
    FAIL() << "a checkpoint after 3 frames when 2 arrived must be refused";
  } catch (const ProtocolError& e) {
    expectContains(e.what(), {"checkpoint message #1", "follows 3 frames, received 2"});
  }
}

}  // namespace
}  // namespace fbmr
