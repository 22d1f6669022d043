// The outputs a simulate run writes to, built from the command line: a publisher (--publish)
// and/or a recording (--record, --record-mr), fed through one OutgoingStream so both see the
// same sequence numbers.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "common/message_io.h"
#include "common/snapshot_file.h"
#include "common/stage.h"
#include "common/transport.h"
#include "simulate/output/output_schedule.h"

namespace fbmr {

struct StageOutputs {
  std::unique_ptr<Publisher> publisher;
  std::unique_ptr<SnapshotFileWriter> recorder;
  bool recordsMr = false;  // --record-mr
  OutgoingStream stream;
  std::uint64_t mrSamplesSkipped = 0;

  // True when some output takes the event's message: a frame always; an mr sample when the
  // recording keeps mr windows or a subscription to mr has reached the publisher. The caller
  // samples the particles only for an event some output takes, and skip()s the others.
  bool takes(const OutputEvent& event) {
    if (event.kind == OutputEvent::Kind::frame || recordsMr) return true;
    return publisher && publisher->hasSubscriptionTo(Topic::mr);
  }
  // An event no output takes: numbered as if it was sent, so the sequence numbers, the end totals
  // and the checkpoints' stream positions are those of a run that sent it.
  void skip(const OutputEvent& event, const OutputSchedule& schedule);
  // One line when mr samples were skipped (how many, and why), nothing otherwise.
  void logSkipped(const StageEnv& env) const;

  // Sends an aborted end: subscribers stop at once with the reason; the recording is kept,
  // marked incomplete, as incompleteRecordingPath(FILE) (common/snapshot_file.h). Called while
  // the run's own error propagates: that error is the one reported, so a failure here (a full
  // disk that cannot take the end either) is dropped.
  void abort(const std::string& reason) noexcept {
    if (!publisher && !recorder) return;
    try {
      stream.finish(EndStatus::aborted, reason);
    } catch (const std::exception&) {}
  }
};

void addOutputOptions(cxxopts::Options& options);

// The stream of a run restarted from a checkpoint at `at` (path names it in errors): numbering
// continues from there, so the stream is the uninterrupted one's tail; the events the restart
// skips (those the interrupted run had sent) must add up to `at`, or the checkpoint is not of
// this scene's schedule. A recording of the restarted run is marked as the run's continuation
// from `at` (simulated time time_s). Without `at` (no restart) it does nothing.
class ResumedStream {
 public:
  // InputError if `at` lies inside an mr window (an end-of-run checkpoint) and the run records
  // the mr windows: a recorded window starts at its first sample.
  ResumedStream(StageOutputs& out, const OutputSchedule& schedule, std::optional<StreamPosition> at, double time_s,
                std::string path);
  void skip(const OutputEvent& event);
  // Before the first event sent after the restart point (and at the end): IoError on a mismatch.
  void check();

 private:
  std::optional<StreamPosition> at_;
  std::uint32_t samplesPerWindow_ = 0;  // the schedule's (0 without mr windows)
  std::string path_;
  StreamPosition skipped_;
  bool checked_ = false;
};

// Emits one scheduled event: a frame (position, velocity, radius), or an mr sample (position;
// velocity and radius at a window's first sample, see common/message.h). Arrays are N x 3 / N.
void emitEvent(OutgoingStream& stream, const OutputEvent& event, const OutputSchedule& schedule, double time_s,
               std::span<const double> position, std::span<const double> velocity, std::span<const double> radius);
// Before any step: --record must not replace the bed it starts from, and the --record and
// --checkpoint directories must be writable (a checkpoint may replace the --restart it came from).
void checkRunOutputPaths(const StageEnv& env, const Scene& scene);
std::unique_ptr<StageOutputs> openStageOutputs(const StageEnv& env, const Scene& scene);

// One checkpoint of a run (docs/stream.md, "Checkpoints"): `save` writes the stage's own
// checkpoint, given the position the stream will stand at after the checkpoint message; then the
// message goes out (a subscriber can never be ahead of the publisher's checkpoint), and the line
// "checkpoint k at t = ... s" is logged. Call only between mr windows (insideMrWindow() false).
// path: the checkpoint file, for the log line's size.
void publishCheckpoint(StageOutputs& out, const StageEnv& env, double time_s, std::uint64_t step,
                       const std::string& path, const std::function<void(const StreamPosition&)>& save);

}  // namespace fbmr
