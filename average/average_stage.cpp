#include "average/average_stage.h"

#include <omp.h>

#include <cmath>
#include <cstdio>

#include "average/averager_state.h"
#include "average/averaging_methods.h"
#include "common/checkpoint_file.h"
#include "common/errors.h"
#include "common/h5.h"
#include "common/map_file.h"
#include "common/message_io.h"
#include "common/progress.h"

namespace fbmr {

namespace {

void addOptions(cxxopts::Options& o) {
  o.add_options()("from", "ENDPOINT to subscribe to, or a recording FILE.h5", cxxopts::value<std::string>())(
      "out", "output map file (.h5)", cxxopts::value<std::string>())(
      "methods", "comma-separated averaging methods",
      cxxopts::value<std::string>()->default_value(
          "frame1,frame2,particle_tophat,particle_gaussian,particle_volume_gaussian"))(
      "timeout-s", "longest silence on a live stream before giving up", cxxopts::value<double>()->default_value("600"))(
      "threads", "OpenMP threads (default: all cores)", cxxopts::value<int>()->default_value("0"));
  addSubscriberCheckpointOptions(o);
  addAcceptPartialOption(o);
}

void run(StageEnv& env) {
  const Scene scene = env.loadScene();
  const std::string from = env.required("from");
  const std::string outPath = env.required("out");
  if (!isHdf5Path(outPath)) throw InputError("--out " + outPath + ": the file name must end in .h5");
  if (const int threads = env.args()["threads"].as<int>(); threads > 0) omp_set_num_threads(threads);
  const auto methods = parseAveragingMethods(env.args()["methods"].as<std::string>());
  const MapGrid grid = MapGrid::fromScene(scene);
  Averager averager(grid, SliceConfig::fromScene(scene), methods);

  const AveragerCheckpoints checkpoints(env, scene);
  checkpoints.restore(averager);
  h5::OutputFile out(outPath);  // opened first so an unwritable path fails before the stream
  SourceOptions options{{Topic::frame}, env.args()["timeout-s"].as<double>(),
                        [&env](const std::string& line) { env.log(line); }, checkpoints.resumeAt(),
                        env.args().count("accept-partial") > 0};
  if (checkpoints.wantsCheckpointMessages()) options.topics.push_back(Topic::checkpoint);
  auto source = openSource(from, options);
  ProgressReporter progress(env.name(), "frames", NAN, "frames/s");
  Snapshot s;
  std::uint64_t particleFrames = 0;
  while (source->next(s)) {
    throwIfStopRequested(env.name());
    if (s.topic() == Topic::checkpoint) checkpoints.save(averager, s);
    if (s.topic() != Topic::frame) continue;
    if (s.velocity.empty() || s.radius.empty())
      throw ProtocolError(source->describe() + ": frame #" + std::to_string(s.header.sequence) +
                          " lacks velocities or radii");
    averager.addFrame({s.position, s.velocity, s.radius});
    particleFrames += s.header.particleCount;
    progress.update(static_cast<double>(averager.frames()), static_cast<double>(averager.frames()),
                    "t = " + std::to_string(s.header.time_s) + " s");
  }
  if (averager.frames() == 0) throw ProtocolError(source->describe() + ": the stream ended without any frame");

  writeMapFileHeader(out.root());
  writeSceneAndProvenance(out.root(), scene, env.provenance());
  MapWriter writer(out.root(), grid);
  const auto maps = averager.maps();
  for (const auto& m : maps) writer.write(m);
  h5::writeAttribute(writer.group(), "frames", static_cast<std::int64_t>(averager.frames()));
  h5::writeAttribute(writer.group(), "particle_frames_outside_grid", static_cast<std::int64_t>(averager.outsideGrid()));
  out.commit();

  progress.finish(static_cast<double>(averager.frames()));
  std::printf("average: %llu frames, %llu particle-frames (%llu outside the map grid), %.2f s -> %s\n",
              static_cast<unsigned long long>(averager.frames()), static_cast<unsigned long long>(particleFrames),
              static_cast<unsigned long long>(averager.outsideGrid()), progress.elapsed_s(), outPath.c_str());
  for (const auto& m : maps) {
    std::size_t defined = 0;
    for (double v : m.velocity_m_s) defined += std::isfinite(v);
    std::printf("  %-26s %zu of %zu pixels defined\n", m.method.c_str(), defined, m.velocity_m_s.size());
  }
}

}  // namespace

StageDefinition averageStage() {
  return {"average", "frame- and particle-based time-averaged velocity maps (paper eq 1-6)", true, addOptions, run};
}

}  // namespace fbmr
