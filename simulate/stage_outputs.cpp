#include "simulate/stage_outputs.h"

#include "common/checkpoint_file.h"
#include "common/errors.h"
#include "common/format.h"
#include "common/output_paths.h"

namespace fbmr {

void addOutputOptions(cxxopts::Options& o) {
  o.add_options()("publish",
                  "bind and publish snapshots on ENDPOINT (ipc:///tmp/x, or tcp://INTERFACE:5555 "
                  "with --keys)",
                  cxxopts::value<std::string>())("wait", "wait for N subscribers before the first message",
                                                 cxxopts::value<int>()->default_value("0"))(
      "wait-timeout-s", "give up waiting for subscribers after this many seconds",
      cxxopts::value<double>()->default_value("120"))("hwm", "messages queued per subscriber before back-pressure",
                                                      cxxopts::value<int>()->default_value("32"))(
      "stall-timeout-s", "drop a subscriber that holds the stream back this long (it reports the gap)",
      cxxopts::value<double>()->default_value("60"))(
      "make-keys", "make a new stream key directory DIR for --keys (CURVE) and exit", cxxopts::value<std::string>())(
      "record", "record frames to FILE.h5", cxxopts::value<std::string>())(
      "record-mr", "also record the mr windows (large: N x 3 doubles per sample)");
  addStreamKeysOption(o);
}

void checkRunOutputPaths(const StageEnv& env, const Scene& scene) {
  const auto& a = env.args();
  std::vector<NamedPath> bed;
  if (scene.isSet("particles.from_file"))
    bed.push_back({"particles.from_file", scene.getString("particles.from_file")});
  if (a.count("checkpoint")) checkOutputPath({"--checkpoint", a["checkpoint"].as<std::string>()}, bed);
  if (a.count("restart")) bed.push_back({"--restart", a["restart"].as<std::string>()});
  if (a.count("record")) checkOutputPath({"--record", a["record"].as<std::string>()}, bed);
}

std::unique_ptr<StageOutputs> openStageOutputs(const StageEnv& env, const Scene& scene) {
  const auto& a = env.args();
  auto out = std::make_unique<StageOutputs>();
  if (a.count("record-mr") && !a.count("record")) throw InputError("--record-mr needs --record FILE.h5");
  if (a.count("record-mr") && !scene.hasTable("mr"))
    throw InputError("--record-mr: the scene " + scene.source() + " has no [mr] table, so there are no mr windows");
  if (a.count("record")) {
    const std::string path = a["record"].as<std::string>();
    if (!isHdf5Path(path)) throw InputError("--record " + path + ": the file name must end in .h5");
    out->recordsMr = a.count("record-mr") > 0;
    out->recorder = std::make_unique<SnapshotFileWriter>(path, scene, env.provenance(), out->recordsMr);
    out->stream.addSink(out->recorder.get());
  }
  if (a.count("publish")) {
    PublisherOptions p;
    p.endpoint = a["publish"].as<std::string>();
    p.waitForSubscribers = a["wait"].as<int>();
    p.waitTimeout_s = a["wait-timeout-s"].as<double>();
    p.highWaterMark = a["hwm"].as<int>();
    if (p.highWaterMark < 1)
      throw InputError("--hwm " + std::to_string(p.highWaterMark) + ": must be at least 1 message");
    p.stallTimeout_s = a["stall-timeout-s"].as<double>();
    if (!(p.stallTimeout_s > 0 && p.stallTimeout_s <= 1e6))
      throw InputError("--stall-timeout-s " + formatNumber(p.stallTimeout_s) + ": must be in (0, 1e6] s");
    p.keysDir = streamKeysDir(a);
    p.log = [&env](const std::string& line) { env.log(line); };
    out->publisher = std::make_unique<Publisher>(p);
    out->stream.addSink(out->publisher.get());
  } else if (a["wait"].as<int>() > 0) {
    throw InputError("--wait needs --publish ENDPOINT");
  }
  return out;
}

ResumedStream::ResumedStream(StageOutputs& out, const OutputSchedule& schedule, std::optional<StreamPosition> at,
                             double time_s, std::string path)
    : at_(at), samplesPerWindow_(schedule.mr() ? schedule.mr()->samplesPerWindow : 0), path_(std::move(path)) {
  if (!at_) return;
  if (out.recordsMr && samplesPerWindow_ && at_->mrSamples != at_->mrWindows * samplesPerWindow_)
    throw InputError(path_ + ": the end of a run inside an mr window (" + std::to_string(at_->mrSamples) +
                     " mr samples, " + std::to_string(at_->mrWindows) + " complete windows of " +
                     std::to_string(samplesPerWindow_) +
                     "): --record-mr cannot start a window's recording there; restart without --record-mr, or "
                     "from a checkpoint message's file (--restart-checkpoint N)");
  out.stream.resumeAt(*at_);
  if (out.recorder) out.recorder->continuesRun(*at_, time_s, path_);
}

void ResumedStream::skip(const OutputEvent& e) {
  if (e.kind == OutputEvent::Kind::frame) {
    ++skipped_.frames;
    return;
  }
  ++skipped_.mrSamples;
  // StreamPosition counts complete windows: an end-of-run checkpoint may lie inside one.
  if (e.sample + 1 == samplesPerWindow_) ++skipped_.mrWindows;
}

void ResumedStream::check() {
  if (!at_ || checked_) return;
  checked_ = true;
  if (skipped_.frames == at_->frames && skipped_.mrSamples == at_->mrSamples && skipped_.mrWindows == at_->mrWindows)
    return;
  auto said = [](const StreamPosition& p) {
    return std::to_string(p.frames) + " frames, " + std::to_string(p.mrSamples) + " mr samples, " +
           std::to_string(p.mrWindows) + " complete mr windows";
  };
  throw IoError(path_ + ": its stream position (" + said(*at_) +
                ") is not where this scene's schedule stands at the restart point (" + said(skipped_) +
                "): a checkpoint of another scene?");
}

void publishCheckpoint(StageOutputs& out, const StageEnv& env, double time_s, std::uint64_t step,
                       const std::string& path, const std::function<void(const StreamPosition&)>& save) {
  const StreamPosition next = out.stream.positionAfterCheckpoint();
  const std::string line = timedCheckpoint(next, time_s, path, [&] { save(next); });
  out.stream.emitCheckpoint(time_s, step);
  env.log(line);
}

namespace {

// An mr sample's window fields (docs/stream.md, "Header").
void setMrWindow(MessageHeader& h, const OutputEvent& e, const OutputSchedule& schedule) {
  const MrWindowLayout& m = *schedule.mr();
  h.windowIndex = e.window;
  h.sampleIndex = e.sample;
  h.samplesPerWindow = m.samplesPerWindow;
  h.windowStart_s = m.windowStart_s(e.window);
  h.sampleInterval_s = m.sampleInterval_s;
}

}  // namespace

void StageOutputs::skip(const OutputEvent& e, const OutputSchedule& schedule) {
  SnapshotView v{};
  v.header.time_s = e.time_s;
  if (e.kind == OutputEvent::Kind::frame) {
    stream.skip(Topic::frame, v);
    return;
  }
  setMrWindow(v.header, e, schedule);
  stream.skip(Topic::mr, v);
  ++mrSamplesSkipped;
}

void StageOutputs::logSkipped(const StageEnv& env) const {
  if (mrSamplesSkipped == 0) return;
  env.log(std::to_string(mrSamplesSkipped) +
          " mr samples not sampled: no output took them (no --record-mr, "
          "no subscriber to mr)");
}

void emitEvent(OutgoingStream& stream, const OutputEvent& e, const OutputSchedule& schedule, double time_s,
               std::span<const double> position, std::span<const double> velocity, std::span<const double> radius) {
  SnapshotView v{};
  v.header.time_s = time_s;
  v.header.particleCount = radius.size();
  v.position = position;
  if (e.kind == OutputEvent::Kind::frame) {
    v.velocity = velocity;
    v.radius = radius;
    stream.emit(Topic::frame, v);
    return;
  }
  setMrWindow(v.header, e, schedule);
  if (e.sample == 0) {
    v.velocity = velocity;
    v.radius = radius;
  }
  stream.emit(Topic::mr, v);
}

}  // namespace fbmr
