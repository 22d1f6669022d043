// The outputs a simulate run writes to, built from the command line: a publisher (--publish)
// and/or a recording (--record, --record-mr), fed through one OutgoingStream so both see the
// same sequence numbers.
#pragma once

#include <memory>

#include "common/message_io.h"
#include "common/snapshot_file.h"
#include "common/stage.h"
#include "common/transport.h"
#include "simulate/output/output_schedule.h"

namespace fbmr {

struct StageOutputs {
  std::unique_ptr<Publisher> publisher;
  std::unique_ptr<SnapshotFileWriter> recorder;
  OutgoingStream stream;

  // Sends an aborted end (subscribers stop at once with the reason); the recording stays uncommitted.
  void abort(const std::string& reason) {
    if (publisher) stream.finish(EndStatus::aborted, reason);
  }
};

void addOutputOptions(cxxopts::Options& options);

// Emits one scheduled event: a frame (position, velocity, radius), or an mr sample (position;
// velocity and radius at a window's first sample, see common/message.h). Arrays are N x 3 / N.
void emitEvent(OutgoingStream& stream, const OutputEvent& event, const OutputSchedule& schedule, double time_s,
               std::span<const double> position, std::span<const double> velocity, std::span<const double> radius);
std::unique_ptr<StageOutputs> openStageOutputs(const StageEnv& env, const Scene& scene);

}  // namespace fbmr
