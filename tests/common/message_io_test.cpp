// Unit tests of common/message_io.cpp: OutgoingStream numbering per topic, totals and the end
// message, seen through a capturing MessageSink; isHdf5Path.
#include "common/message_io.h"
#include "tests/support/capturing_sink.h"

#include <gtest/gtest.h>

#include <vector>

namespace fbmr {

namespace {

using testing::CapturingSink;

TEST(OutgoingStream, NumbersEachTopicFromZeroAndKeepsTotals) {
  CapturingSink a, b;
  OutgoingStream out;
  out.addSink(&a);
  out.addSink(&b);
  const std::vector<double> pos{1, 2, 3}, vel{4, 5, 6}, rad{0.5};
  auto frame = [&] {
    SnapshotView v{};
    v.header.particleCount = 1;
    v.position = pos;
    v.velocity = vel;
    v.radius = rad;
    return v;
  };
  auto mr = [&](std::uint32_t sample) {
    SnapshotView v{};
    v.header.particleCount = 1;
    v.header.sampleIndex = sample;
    v.header.samplesPerWindow = 2;
    v.position = pos;
    return v;
  };
  out.emit(Topic::frame, frame());
  out.emit(Topic::mr, mr(0));
  out.emit(Topic::mr, mr(1));
  out.emit(Topic::frame, frame());
  out.emit(Topic::mr, mr(0));
  out.emit(Topic::mr, mr(1));
  out.emit(Topic::mr, mr(0));  // a window left incomplete
  out.emit(Topic::frame, frame());
  EXPECT_EQ(out.totals().frames, 3u);
  EXPECT_EQ(out.totals().mrSamples, 5u);
  EXPECT_EQ(out.totals().mrWindows, 2u);
  out.finish(EndStatus::complete, "done");

  ASSERT_EQ(a.messages.size(), 9u);
  ASSERT_EQ(b.messages.size(), 9u) << "every sink gets every message";
  const Topic topics[] = {Topic::frame, Topic::mr, Topic::mr,    Topic::frame, Topic::mr,
                          Topic::mr,    Topic::mr, Topic::frame, Topic::end};
  const std::uint64_t sequences[] = {0, 0, 1, 1, 2, 3, 4, 2, 0};
  for (std::size_t i = 0; i < a.messages.size(); ++i) {
    const MessageHeader& h = a.messages[i].header;
    EXPECT_EQ(h.magic, c_messageMagic) << "message " << i;
    EXPECT_EQ(h.version, c_messageVersion) << "message " << i;
    EXPECT_EQ(h.topic, static_cast<std::uint16_t>(topics[i])) << "message " << i;
    EXPECT_EQ(h.sequence, sequences[i]) << "message " << i;
    EXPECT_EQ(b.messages[i].header.sequence, sequences[i]) << "message " << i;
  }
  EXPECT_EQ(a.messages[0].header.fields, fieldPosition | fieldVelocity | fieldRadius);
  EXPECT_EQ(a.messages[1].header.fields, static_cast<std::uint32_t>(fieldPosition));
  EXPECT_EQ(a.messages[0].velocity, vel);
  const Snapshot& end = a.messages.back();
  EXPECT_EQ(end.header.fields, 0u);
  EXPECT_EQ(end.totals.frames, 3u);
  EXPECT_EQ(end.totals.mrSamples, 5u);
  EXPECT_EQ(end.totals.mrWindows, 2u);
  EXPECT_EQ(end.totals.status, static_cast<std::uint32_t>(EndStatus::complete));
  EXPECT_EQ(end.endReason, "done");
}

TEST(OutgoingStream, AbortedFinishCarriesStatusAndReason) {
  CapturingSink sink;
  OutgoingStream out;
  out.addSink(&sink);
  out.finish(EndStatus::aborted, "interrupted");
  ASSERT_EQ(sink.messages.size(), 1u);
  EXPECT_EQ(sink.messages[0].topic(), Topic::end);
  EXPECT_EQ(sink.messages[0].totals.status, static_cast<std::uint32_t>(EndStatus::aborted));
  EXPECT_EQ(sink.messages[0].totals.frames, 0u);
  EXPECT_EQ(sink.messages[0].endReason, "interrupted");
}

TEST(MessageIo, IsHdf5Path) {
  EXPECT_TRUE(isHdf5Path("run.h5"));
  EXPECT_TRUE(isHdf5Path("/tmp/a.b/run.hdf5"));
  EXPECT_FALSE(isHdf5Path("tcp://127.0.0.1:5555"));
  EXPECT_FALSE(isHdf5Path("ipc:///tmp/h5"));
  EXPECT_FALSE(isHdf5Path("h5"));
}

}  // namespace
}  // namespace fbmr
