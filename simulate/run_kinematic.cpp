#include "simulate/run_kinematic.h"

#include <cstdio>
#include <vector>

#include "common/progress.h"
#include "simulate/kinematic/kinematic_field.h"
#include "simulate/output/output_schedule.h"
#include "simulate/stage_outputs.h"

namespace fbmr {

void runKinematic(StageEnv& env, const Scene& scene) {
  const KinematicMotion motion(KinematicConfig::fromScene(scene));
  OutputSchedule schedule = OutputSchedule::fromScene(scene);
  auto out = openStageOutputs(env, scene);
  const std::size_t n = motion.count();
  std::vector<double> position(3 * n), velocity(3 * n);
  ProgressReporter progress(env.name(), "t [s]", schedule.lastEventTime_s(), "messages/s");
  std::uint64_t events = 0;
  try {
    // Positions are analytic in t, so each output event is evaluated directly.
    while (auto e = schedule.next()) {
      throwIfStopRequested(env.name());
      motion.evaluate(e->time_s, position, velocity);
      emitEvent(out->stream, *e, schedule, e->time_s, position, velocity, motion.radius());
      ++events;
      progress.update(e->time_s, static_cast<double>(events));
    }
  } catch (const std::exception& e) {
    out->abort(e.what());
    throw;
  }
  out->stream.finish(EndStatus::complete, "");
  progress.finish(static_cast<double>(events));
  const EndTotals& t = out->stream.totals();
  std::printf("simulate: %s: %zu particles, %llu frames, %llu mr samples in %llu windows, %.2f s wall",
              scene.source().c_str(), n, static_cast<unsigned long long>(t.frames),
              static_cast<unsigned long long>(t.mrSamples), static_cast<unsigned long long>(t.mrWindows),
              progress.elapsed_s());
  if (out->publisher) std::printf(", %.2f s waiting for slow subscribers", out->publisher->blockedSeconds());
  std::printf("\n");
}

}  // namespace fbmr
