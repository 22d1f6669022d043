#include "simulate/simulate_stage.h"

#include <omp.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <vector>

#include "common/errors.h"
#include "common/message_io.h"
#include "common/progress.h"
#include "common/snapshot_file.h"
#include "common/transport.h"
#include "simulate/kinematic/kinematic_field.h"
#include "simulate/output/output_schedule.h"

namespace fbmr {

namespace {

void addOptions(cxxopts::Options& o) {
  o.add_options()("publish", "bind and publish snapshots on ENDPOINT (tcp://*:5555, ipc:///tmp/x)",
                  cxxopts::value<std::string>())(
      "wait", "wait for N subscribers before the first message", cxxopts::value<int>()->default_value("0"))(
      "wait-timeout-s", "give up waiting for subscribers after this many seconds",
      cxxopts::value<double>()->default_value("120"))(
      "hwm", "messages queued per subscriber before back-pressure", cxxopts::value<int>()->default_value("32"))(
      "record", "record frames to FILE.h5", cxxopts::value<std::string>())(
      "record-mr", "also record the mr windows (large: N x 3 doubles per sample)")(
      "threads", "OpenMP threads (default: all cores)", cxxopts::value<int>()->default_value("0"));
}

// Sinks built from the command line; the file sink commits only on a complete end message.
struct Outputs {
  std::unique_ptr<Publisher> publisher;
  std::unique_ptr<SnapshotFileWriter> recorder;
  OutgoingStream stream;
};

Outputs openOutputs(const StageEnv& env, const Scene& scene) {
  const auto& a = env.args();
  Outputs out;
  if (a.count("record-mr") && !a.count("record")) throw InputError("--record-mr needs --record FILE.h5");
  if (a.count("record-mr") && !scene.hasTable("mr"))
    throw InputError("--record-mr: the scene " + scene.source() + " has no [mr] table, so there are no mr windows");
  if (a.count("record")) {
    const std::string path = a["record"].as<std::string>();
    if (!isHdf5Path(path)) throw InputError("--record " + path + ": the file name must end in .h5");
    out.recorder = std::make_unique<SnapshotFileWriter>(path, scene, env.provenance(), a.count("record-mr") > 0);
    out.stream.addSink(out.recorder.get());
  }
  if (a.count("publish")) {
    PublisherOptions p;
    p.endpoint = a["publish"].as<std::string>();
    p.waitForSubscribers = a["wait"].as<int>();
    p.waitTimeout_s = a["wait-timeout-s"].as<double>();
    p.highWaterMark = a["hwm"].as<int>();
    if (p.waitForSubscribers > 0) env.log("waiting for " + std::to_string(p.waitForSubscribers) + " subscriber(s) on " + p.endpoint);
    out.publisher = std::make_unique<Publisher>(p);
    out.stream.addSink(out.publisher.get());
  } else if (a["wait"].as<int>() > 0) {
    throw InputError("--wait needs --publish ENDPOINT");
  }
  return out;
}

// A kinematic scene: positions are analytic in t, so each output event is evaluated directly.
void runKinematic(StageEnv& env, const Scene& scene) {
  const KinematicMotion motion(KinematicConfig::fromScene(scene));
  OutputSchedule schedule = OutputSchedule::fromScene(scene);
  Outputs out = openOutputs(env, scene);
  const std::size_t n = motion.count();
  std::vector<double> position(3 * n), velocity(3 * n);
  const double tEnd = schedule.lastEventTime_s();
  ProgressReporter progress(env.name(), "t [s]", tEnd);
  std::uint64_t events = 0;
  try {
    while (auto e = schedule.next()) {
      throwIfStopRequested(env.name());
      motion.evaluate(e->time_s, position, velocity);
      SnapshotView v{};
      v.header.time_s = e->time_s;
      v.header.particleCount = n;
      v.position = position;
      if (e->kind == OutputEvent::Kind::frame) {
        v.velocity = velocity;
        v.radius = motion.radius();
        out.stream.emit(Topic::frame, v);
      } else {
        const MrWindowLayout& m = *schedule.mr();
        v.header.windowIndex = e->window;
        v.header.sampleIndex = e->sample;
        v.header.samplesPerWindow = m.samplesPerWindow;
        v.header.windowStart_s = m.windowStart_s(e->window);
        v.header.sampleInterval_s = m.sampleInterval_s;
        if (e->sample == 0) {  // velocities and radii once per window (message.h)
          v.velocity = velocity;
          v.radius = motion.radius();
        }
        out.stream.emit(Topic::mr, v);
      }
      ++events;
      progress.update(e->time_s, static_cast<double>(events), "messages");
    }
  } catch (const std::exception& e) {
    // Tell subscribers at once rather than letting them time out; the file is not committed.
    if (out.publisher) out.stream.finish(EndStatus::aborted, e.what());
    throw;
  }
  out.stream.finish(EndStatus::complete, "");
  progress.finish(static_cast<double>(events));
  const EndTotals& t = out.stream.totals();
  std::printf("simulate: %s: %zu particles, %llu frames, %llu mr samples in %llu windows, %.2f s wall",
              scene.source().c_str(), n, static_cast<unsigned long long>(t.frames),
              static_cast<unsigned long long>(t.mrSamples), static_cast<unsigned long long>(t.mrWindows),
              progress.elapsed_s());
  if (out.publisher) std::printf(", %.2f s waiting for slow subscribers", out.publisher->blockedSeconds());
  std::printf("\n");
}

void run(StageEnv& env) {
  const Scene scene = env.loadScene();
  if (const int threads = env.args()["threads"].as<int>(); threads > 0) omp_set_num_threads(threads);
  const std::string kind = scene.getString("motion.kind");
  if (kind == "kinematic") {
    runKinematic(env, scene);
    return;
  }
  throw InputError(scene.where("motion.kind") + " = \"" + kind +
                   "\": the DEM solver is not part of this build yet; use a kinematic scene "
                   "(motion.kind = \"kinematic\", e.g. scenes/kinematic_plug.toml)");
}

}  // namespace

StageDefinition simulateStage() {
  return {"simulate", "DEM-CFD or prescribed-motion simulation of the bed; publishes and records snapshots", true,
          addOptions, run};
}

}  // namespace fbmr
