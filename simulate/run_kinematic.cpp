#include "simulate/run_kinematic.h"

#include <cmath>
#include <cstdio>
#include <vector>

#include "common/checkpoint_file.h"
#include "common/errors.h"
#include "common/format.h"
#include "common/h5.h"
#include "common/progress.h"
#include "simulate/consulted_keys.h"
#include "simulate/kinematic/kinematic_field.h"
#include "simulate/output/output_schedule.h"
#include "simulate/scene_tables.h"
#include "simulate/stage_outputs.h"

namespace fbmr {

namespace {

// A kinematic run's checkpoint: positions are analytic in t, so its state is the time of the
// next event and the stream position (docs/stream.md, "Checkpoints").
//   root attrs format = "fluidbed-mr kinematic checkpoint", format_version = 1, complete, time_s;
//   /stream, /scene, /provenance.
constexpr h5::FileFormat c_kinematicCheckpointFormat{"fluidbed-mr kinematic checkpoint", 1, "kinematic checkpoint"};

void writeKinematicCheckpoint(const std::string& path, double time_s, const StreamPosition& next, const Scene& scene,
                              const Provenance& provenance) {
  h5::OutputFile out(path);
  h5::writeFormat(out.root(), c_kinematicCheckpointFormat);
  h5::writeAttribute(out.root(), "time_s", time_s);
  writeSceneAndProvenance(out.root(), scene, provenance);
  writeStreamPosition(out.root(), next);
  commitCheckpoint(out);
}

struct KinematicRestart {
  double time_s = 0.0;
  std::optional<StreamPosition> next;
};

KinematicRestart readKinematicCheckpoint(const std::string& path) {
  if (path.empty()) return {};
  h5::Handle f = h5::openFormatted(path, c_kinematicCheckpointFormat);
  KinematicRestart r{h5::readDoubleAttribute(f.get(), "time_s", path), readStreamPosition(f.get(), path)};
  if (!r.next) throw IoError(path + ": kinematic checkpoint without /stream");
  return r;
}

}  // namespace

void runKinematic(StageEnv& env, const Scene& scene) {
  const KinematicMotion motion(KinematicConfig::fromScene(scene));
  OutputSchedule schedule = OutputSchedule::fromScene(scene);
  const auto& a = env.args();
  checkRunOutputPaths(env, scene);
  const std::string checkpointPath = a.count("checkpoint") ? a["checkpoint"].as<std::string>() : "";
  const double checkpointEvery_s = a.count("checkpoint-interval-s") ? a["checkpoint-interval-s"].as<double>() : 0.0;
  if (checkpointEvery_s > 0 && checkpointPath.empty())
    throw InputError("--checkpoint-interval-s needs --checkpoint FILE.h5");
  const std::string restartPath = restartFileOf(env, c_kinematicCheckpointFormat);
  const KinematicRestart restart = readKinematicCheckpoint(restartPath);
  auto out = openStageOutputs(env, scene);
  ResumedStream resumed(*out, schedule, restart.next, restart.time_s, restartPath);
  const std::size_t n = motion.count();
  std::vector<double> position(3 * n), velocity(3 * n);
  env.warnUnreadSceneKeys(scene, c_simulateRunTables);
  if (listReadKeysInstead(env, scene)) return;
  ProgressReporter progress(env.name(), "t [s]", schedule.lastEventTime_s(), "messages/s");
  std::uint64_t events = 0, skipped = 0;
  // Checkpoints fall before the first event at or after each multiple of the interval that is
  // not inside an mr window.
  double checkpointDue_s =
      checkpointEvery_s > 0 ? checkpointEvery_s * (std::floor(restart.time_s / checkpointEvery_s) + 1) : INFINITY;
  auto save = [&](double time_s) {
    return [&, time_s](const StreamPosition& next) {
      writeKinematicCheckpoint(checkpointPath, time_s, next, scene, env.provenance());
    };
  };
  try {
    // Positions are analytic in t, so each output event is evaluated directly.
    while (auto e = schedule.next()) {
      throwIfStopRequested(env.name());
      if (restart.next && skipped < restart.next->frames + restart.next->mrSamples) {
        resumed.skip(*e);  // sent by the interrupted run
        ++skipped;
        continue;
      }
      if (restart.next && events == 0 && e->time_s != restart.time_s)
        throw IoError(restartPath + ": the checkpoint is at t = " + formatted("%.9g", restart.time_s) +
                      " s, this scene's schedule is at " + formatted("%.9g", e->time_s) + " s there: another scene?");
      resumed.check();
      if (e->time_s >= checkpointDue_s && !out->stream.insideMrWindow()) {
        publishCheckpoint(*out, env, e->time_s, 0, checkpointPath, save(e->time_s));
        checkpointDue_s = checkpointEvery_s * (std::floor(e->time_s / checkpointEvery_s) + 1);
      }
      if (out->takes(*e)) {
        motion.evaluate(e->time_s, position, velocity);
        emitEvent(out->stream, *e, schedule, e->time_s, position, velocity, motion.radius());
      } else {
        out->skip(*e, schedule);
      }
      ++events;
      progress.update(e->time_s, static_cast<double>(events));
    }
    resumed.check();
  } catch (const std::exception& e) {
    out->abort(e.what());
    throw;
  }
  out->stream.finish(EndStatus::complete, "");
  if (!checkpointPath.empty())
    writeKinematicCheckpoint(checkpointPath, schedule.lastEventTime_s(), out->stream.position(), scene,
                             env.provenance());
  progress.finish(static_cast<double>(events));
  out->logSkipped(env);
  const EndTotals& t = out->stream.totals();
  std::printf("simulate: %s: %zu particles, %llu frames, %llu mr samples in %llu windows, %.2f s wall",
              scene.source().c_str(), n, static_cast<unsigned long long>(t.frames),
              static_cast<unsigned long long>(t.mrSamples), static_cast<unsigned long long>(t.mrWindows),
              progress.elapsed_s());
  if (out->publisher) std::printf(", %.2f s waiting for slow subscribers", out->publisher->blockedSeconds());
  std::printf("\n");
}

}  // namespace fbmr
