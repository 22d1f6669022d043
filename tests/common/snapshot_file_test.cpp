// Unit tests of common/snapshot_file.cpp: recording a stream (frames and mr samples) with
// SnapshotFileWriter and replaying it with SnapshotFileReader gives back the same messages.
#include "common/snapshot_file.h"
#include "tests/support/capturing_sink.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <vector>

#include "common/errors.h"
#include "common/scene.h"
#include "tests/common/temp_dir.h"
#include "tests/support/expect_message.h"

namespace fbmr {
namespace {

using testing::CapturingSink;

constexpr std::size_t c_n = 3;  // particles

std::vector<double> ramp(double start, double step, std::size_t n) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = start + step * i;
  return v;
}

Provenance testProvenance() {
  return {.program = "test",
          .version = "0.0",
          .commandLine = "snapshot_file_test",
          .startTime = "2024-01-01T00:00:00Z",
          .host = "host",
          .gitCommit = "0123456789ab",
          .inputs = {}};
}

// Emits, in time order (a frame first on a tie, as the simulation does): a frame at 0, window 0
// (2 samples from t = 0), a frame at 0.01, window 1 (2 samples from 0.01), then end. Every
// message goes to both the writer and the capture.
void emitRun(OutgoingStream& out, const std::vector<double>& radius) {
  auto frame = [&](double t, double seed) {
    const auto pos = ramp(seed, 1e-3, 3 * c_n), vel = ramp(-seed, 0.01, 3 * c_n);
    SnapshotView v{};
    v.header.time_s = t;
    v.header.particleCount = c_n;
    v.position = pos;
    v.velocity = vel;
    v.radius = radius;
    out.emit(Topic::frame, v);
  };
  auto sample = [&](std::uint32_t window, std::uint32_t s) {
    const double start = 0.01 * window;
    const auto pos = ramp(0.002 * window + 1e-4 * s, 1e-4, 3 * c_n);
    const auto vel = ramp(0.3 * window, -0.02, 3 * c_n);
    SnapshotView v{};
    v.header.time_s = start + 1e-5 * s;
    v.header.particleCount = c_n;
    v.header.windowIndex = window;
    v.header.sampleIndex = s;
    v.header.samplesPerWindow = 2;
    v.header.windowStart_s = start;
    v.header.sampleInterval_s = 1e-5;
    v.position = pos;
    if (s == 0) {  // velocities (and radii) only at a window's first sample
      v.velocity = vel;
      v.radius = radius;
    }
    out.emit(Topic::mr, v);
  };
  frame(0.0, 0.001);
  sample(0, 0);
  sample(0, 1);
  frame(0.01, 0.004);
  sample(1, 0);
  sample(1, 1);
  out.finish(EndStatus::complete, "done");
}

void expectSameSnapshot(const Snapshot& expected, const Snapshot& actual, std::size_t index) {
  SCOPED_TRACE("message " + std::to_string(index));
  const MessageHeader &e = expected.header, &a = actual.header;
  EXPECT_EQ(a.magic, e.magic);
  EXPECT_EQ(a.version, e.version);
  EXPECT_EQ(a.topic, e.topic);
  EXPECT_EQ(a.sequence, e.sequence);
  EXPECT_EQ(a.time_s, e.time_s);
  if (expected.topic() == Topic::end) {
    EXPECT_EQ(actual.totals.frames, expected.totals.frames);
    EXPECT_EQ(actual.totals.mrSamples, expected.totals.mrSamples);
    EXPECT_EQ(actual.totals.mrWindows, expected.totals.mrWindows);
    EXPECT_EQ(actual.totals.status, expected.totals.status);
    EXPECT_EQ(actual.endReason, expected.endReason);
    return;
  }
  EXPECT_EQ(a.particleCount, e.particleCount);
  EXPECT_EQ(a.fields, e.fields);
  EXPECT_EQ(a.windowIndex, e.windowIndex);
  EXPECT_EQ(a.sampleIndex, e.sampleIndex);
  EXPECT_EQ(a.samplesPerWindow, e.samplesPerWindow);
  EXPECT_EQ(a.windowStart_s, e.windowStart_s);
  EXPECT_EQ(a.sampleInterval_s, e.sampleInterval_s);
  EXPECT_EQ(actual.position, expected.position);
  EXPECT_EQ(actual.velocity, expected.velocity);
  EXPECT_EQ(actual.radius, expected.radius);
}

TEST(SnapshotFile, FramesAndMrRoundTrip) {
  testing::TempDir dir;
  const std::string path = dir.file("run.h5");
  const Scene scene = Scene::fromString("[particles]\ncount = 3\n[mr]\naverages = 1\n", "scene.toml");
  const std::vector<double> radius{6e-4, 5e-4, 7e-4};
  CapturingSink capture;
  {
    SnapshotFileWriter writer(path, scene, testProvenance(), /*recordMr=*/true);
    OutgoingStream out;
    out.addSink(&writer);
    out.addSink(&capture);
    emitRun(out, radius);
    EXPECT_TRUE(std::filesystem::exists(path)) << "the complete end message commits the file";
  }
  ASSERT_EQ(capture.messages.size(), 7u);

  SnapshotFileReader reader(path, {Topic::frame, Topic::mr});
  EXPECT_EQ(reader.describe(), path);
  EXPECT_EQ(reader.sceneToml(), scene.effectiveToml());
  std::vector<Snapshot> replay;
  Snapshot s;
  while (reader.next(s)) replay.push_back(s);
  replay.push_back(s);  // the end message is in `s` when next() returns false
  ASSERT_EQ(replay.size(), capture.messages.size());
  for (std::size_t i = 0; i < replay.size(); ++i) expectSameSnapshot(capture.messages[i], replay[i], i);
  EXPECT_FALSE(reader.next(s)) << "nothing after the end";
}

TEST(SnapshotFile, FramesOnlyReplay) {
  testing::TempDir dir;
  const std::string path = dir.file("run.h5");
  const Scene scene = Scene::fromString("", "scene.toml");
  CapturingSink capture;
  {
    SnapshotFileWriter writer(path, scene, testProvenance(), /*recordMr=*/false);
    OutgoingStream out;
    out.addSink(&writer);
    out.addSink(&capture);
    emitRun(out, {6e-4, 5e-4, 7e-4});
  }
  SnapshotFileReader reader(path, {Topic::frame});
  Snapshot s;
  std::vector<std::uint64_t> sequences;
  std::vector<double> times;
  while (reader.next(s)) {
    ASSERT_EQ(s.topic(), Topic::frame);
    sequences.push_back(s.header.sequence);
    times.push_back(s.header.time_s);
  }
  EXPECT_EQ(sequences, (std::vector<std::uint64_t>{0, 1}));
  EXPECT_EQ(times, (std::vector<double>{0.0, 0.01}));
  EXPECT_EQ(s.topic(), Topic::end);
  EXPECT_EQ(s.totals.frames, 2u);
  EXPECT_EQ(s.totals.mrSamples, 0u) << "mr samples not recorded are not counted in the file";
}

TEST(SnapshotFile, MrRequestedFromAFileWithoutMrIsAnIoError) {
  testing::TempDir dir;
  const std::string path = dir.file("run.h5");
  {
    SnapshotFileWriter writer(path, Scene::fromString("", "scene.toml"), testProvenance(), /*recordMr=*/false);
    OutgoingStream out;
    out.addSink(&writer);
    emitRun(out, {6e-4, 5e-4, 7e-4});
  }
  try {
    SnapshotFileReader reader(path, {Topic::mr});
    ADD_FAILURE() << "expected an IoError asking for mr windows from " << path;
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": has no mr windows"), std::string::npos) << e.what();
  }
}

// Frame k of a run cut short: positions and velocities that name the frame.
void emitFrame(OutgoingStream& out, std::uint64_t k) {
  const auto pos = ramp(1e-3 * k, 1e-4, 3 * c_n), vel = ramp(-0.01 * k, 0.01, 3 * c_n);
  const std::vector<double> r(c_n, 5e-4);
  SnapshotView v{};
  v.header.time_s = 0.01 * k;
  v.header.particleCount = c_n;
  v.position = pos;
  v.velocity = vel;
  v.radius = r;
  out.emit(Topic::frame, v);
}

void emitSample(OutgoingStream& out, std::uint32_t window, std::uint32_t s) {
  const auto pos = ramp(0.002 * window + 1e-4 * s, 1e-4, 3 * c_n), vel = ramp(0.3, -0.02, 3 * c_n);
  const std::vector<double> r(c_n, 5e-4);
  SnapshotView v{};
  v.header.time_s = 0.01 * window + 1e-5 * s;
  v.header.particleCount = c_n;
  v.header.windowIndex = window;
  v.header.sampleIndex = s;
  v.header.samplesPerWindow = 2;
  v.header.windowStart_s = 0.01 * window;
  v.header.sampleInterval_s = 1e-5;
  v.position = pos;
  if (s == 0) {
    v.velocity = vel;
    v.radius = r;
  }
  out.emit(Topic::mr, v);
}

// A run stopped by a signal or an error keeps its recording as run.partial.h5 (complete = 0);
// readers refuse it unless told to accept it, and then replay the frames and whole windows.
TEST(SnapshotFile, AbortedRunIsKeptMarkedIncomplete) {
  testing::TempDir dir;
  const std::string path = dir.file("run.h5");
  {
    SnapshotFileWriter writer(path, Scene::fromString("", "scene.toml"), testProvenance(), /*recordMr=*/true);
    OutgoingStream out;
    out.addSink(&writer);
    emitFrame(out, 0);
    emitSample(out, 0, 0);
    emitSample(out, 0, 1);
    emitFrame(out, 1);
    emitSample(out, 1, 0);  // window 1 is cut short
    out.finish(EndStatus::aborted, "stopped by signal");
  }
  const std::string kept = dir.file("run.partial.h5");
  EXPECT_EQ(incompleteRecordingPath(path), kept);
  EXPECT_FALSE(std::filesystem::exists(path)) << "a recording cut short never takes the complete name";
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
  ASSERT_TRUE(std::filesystem::exists(kept));
  const std::string refused = testing::messageOf<IoError>([&] { SnapshotFileReader(kept, {Topic::frame, Topic::mr}); });
  testing::expectContains(refused, {kept + ": incomplete recording (stopped by signal): it holds 2 frames and 2 mr "
                                           "samples in 1 whole windows; replay it with --accept-partial"});
  std::string said;
  SnapshotFileReader reader(kept, {Topic::frame, Topic::mr},
                            {std::nullopt, true, [&](const std::string& l) { said = l; }});
  testing::expectContains(said, {"holds 2 frames", "--accept-partial"});
  Snapshot s;
  std::vector<std::string> order;
  while (reader.next(s)) order.push_back(std::string(topicName(s.topic())) + std::to_string(s.header.sequence));
  EXPECT_EQ(order, (std::vector<std::string>{"frame0", "mr0", "mr1", "frame1"}));
  EXPECT_EQ(s.topic(), Topic::end);
  EXPECT_EQ(s.totals.frames, 2u);
  EXPECT_EQ(s.totals.mrSamples, 2u);
}

// A killed writer leaves run.h5.partial with every frame up to its last flush (every
// c_flushEveryFrames frames); _exit in a child stands for the kill (no destructor, no close).
TEST(SnapshotFile, KilledWriterLeavesItsFlushedFrames) {
  testing::TempDir dir;
  const std::string path = dir.file("run.h5");
  const std::uint64_t written = c_flushEveryFrames + 3;
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    auto* writer = new SnapshotFileWriter(path, Scene::fromString("", "scene.toml"), testProvenance(), false);
    OutgoingStream out;
    out.addSink(writer);
    for (std::uint64_t k = 0; k < written; ++k) emitFrame(out, k);
    _exit(0);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  const std::string left = path + ".partial";
  ASSERT_TRUE(std::filesystem::exists(left));
  testing::expectContains(testing::messageOf<IoError>([&] { SnapshotFileReader(left, {Topic::frame}); }),
                          {left + ": incomplete recording (its writer was killed)", "--accept-partial"});
  SnapshotFileReader reader(left, {Topic::frame}, {std::nullopt, true, {}});
  Snapshot s;
  std::uint64_t frames = 0;
  while (reader.next(s)) {
    EXPECT_EQ(s.header.time_s, 0.01 * frames);
    EXPECT_EQ(s.position, ramp(1e-3 * frames, 1e-4, 3 * c_n));
    ++frames;
  }
  EXPECT_GE(frames, c_flushEveryFrames);
  EXPECT_LE(frames, written);
}

TEST(SnapshotFile, MapFileIsNotASnapshotRecording) {
  testing::TempDir dir;
  const std::string path = dir.file("maps.h5");
  {
    h5::OutputFile file(path);
    h5::writeAttribute(file.root(), "format", std::string("fluidbed-mr maps"));
    file.commit();
  }
  try {
    SnapshotFileReader reader(path, {Topic::frame});
    ADD_FAILURE() << "expected an IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": not a fluidbed-mr snapshot recording"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace fbmr
