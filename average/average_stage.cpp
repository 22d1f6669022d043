#include "average/average_stage.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "average/average_file.h"
#include "average/average_merge.h"
#include "average/averager_state.h"
#include "average/averaging_methods.h"
#include "common/checkpoint_file.h"
#include "common/errors.h"
#include "common/format.h"
#include "common/h5.h"
#include "common/message_io.h"
#include "common/output_paths.h"
#include "common/progress.h"
#include "common/snapshot_values.h"

namespace fbmr {

namespace {

void addOptions(cxxopts::Options& o) {
  o.add_options()("from", "ENDPOINT to subscribe to, or a recording FILE.h5", cxxopts::value<std::string>())(
      "out", "output map file (.h5)", cxxopts::value<std::string>())(
      "methods", "comma-separated averaging methods",
      cxxopts::value<std::string>()->default_value(
          "frame1,frame2,particle_tophat,particle_gaussian,particle_volume_gaussian"))(
      "timeout-s", "longest silence on a live stream before giving up, s",
      cxxopts::value<double>()->default_value(formatNumber(SourceOptions{}.timeout_s)))(
      "merge", "members' average outputs to sum into one set of maps: --merge A.h5 B.h5 ...",
      cxxopts::value<std::vector<std::string>>());
  addSubscriberCheckpointOptions(o);
  addAcceptPartialOption(o);
  addStreamKeysOption(o);
  o.parse_positional({"merge"});
}

void printMaps(const std::vector<VelocityMap>& maps) {
  for (const auto& m : maps) {
    std::size_t defined = 0;
    for (double v : m.velocity_m_s) defined += std::isfinite(v);
    std::printf("  %-26s %zu of %zu pixels defined\n", m.method.c_str(), defined, m.velocity_m_s.size());
  }
}

// A map defined at no pixel is an empty result, not a map: refused, so that nothing downstream
// reads it as one (every frame's particles fell outside the slice or the grid).
void requireDefinedPixels(const std::vector<VelocityMap>& maps, const std::string& from, std::uint64_t frames) {
  for (const auto& m : maps)
    if (std::none_of(m.velocity_m_s.begin(), m.velocity_m_s.end(), [](double v) { return std::isfinite(v); }))
      throw InputError(from + ": the " + m.method + " map is defined at no pixel after " + std::to_string(frames) +
                       " frames (no particle in the slice: check map.* and average.slice_*); nothing written");
}

void merge(StageEnv& env) {
  const auto paths = env.args()["merge"].as<std::vector<std::string>>();
  const std::string outPath = env.required("out");
  for (const char* flag : {"scene", "set", "from"})
    if (env.args().count(flag))
      throw InputError("--merge " + joined(paths) + ": a merge takes the scenes stored in its member files; drop --" +
                       flag);
  if (!isHdf5Path(outPath)) throw InputError("--out " + outPath + ": the file name must end in .h5");
  if (std::find(paths.begin(), paths.end(), outPath) != paths.end())
    throw InputError("--out " + outPath + " is one of the --merge inputs");
  std::vector<NamedPath> members;
  for (const auto& p : paths) members.push_back({"--merge", p});
  checkOutputPath({"--out", outPath}, members);
  h5::OutputFile out(outPath);
  const MergedAverages merged = mergeAverages(paths);
  const StoredAverages& sum = merged.sum;
  if (!merged.missing.empty()) {
    const std::string what = merged.missingText + " missing: the merge holds " + std::to_string(sum.sums.frames) +
                             " frames of members " + sum.study.describeHeld();
    if (!env.args().count("accept-partial"))
      throw InputError("--merge: " + what + " (pass --accept-partial to merge a partial study)");
    env.log("warning: partial study: " + what);
  }
  const Scene scene = Scene::fromString(sum.sceneToml, merged.scenePath + ":/scene");
  writeAverages(out, scene, env.provenance(), sum.grid, sum.slice, sum.sums, sum.study);
  out.commit();
  std::printf("average: merged members %s of %d (%zu files), %llu frames -> %s\n", sum.study.describeHeld().c_str(),
              sum.study.members, paths.size(), static_cast<unsigned long long>(sum.sums.frames), outPath.c_str());
  printMaps(mapsFromSums(sum.grid, sum.slice, sum.sums));
}

void average(StageEnv& env) {
  const Scene scene = env.loadScene();
  const StudyMember member = StudyMember::fromScene(scene);
  const std::string from = env.required("from");
  const std::string outPath = env.required("out");
  if (!isHdf5Path(outPath)) throw InputError("--out " + outPath + ": the file name must end in .h5");
  checkOutputPath({"--out", outPath}, {{"--from", from}});
  const auto methods = parseAveragingMethods(env.args()["methods"].as<std::string>());
  const MapGrid grid = MapGrid::fromScene(scene);
  const SliceConfig slice = SliceConfig::fromScene(scene);
  Averager averager(grid, slice, methods);
  env.warnUnreadSceneKeys(scene, {"slice", "map", "study"});

  const AveragerCheckpoints checkpoints(env, scene);
  checkpoints.restore(averager);
  h5::OutputFile out(outPath);  // opened first so an unwritable path fails before the stream
  SourceOptions options;
  options.topics = {Topic::frame};
  options.timeout_s = env.args()["timeout-s"].as<double>();
  options.log = [&env](const std::string& line) { env.log(line); };
  options.resumeAt = checkpoints.resumeAt();
  options.acceptPartial = env.args().count("accept-partial") > 0;
  if (checkpoints.wantsCheckpointMessages()) options.topics.push_back(Topic::checkpoint);
  options.keysDir = streamKeysDir(env.args());
  options.maxPartBytes = streamPartLimitBytes(static_cast<std::uint64_t>(scene.getInt("particles.count")));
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
    checkSnapshotValues(s.view(), source->describe());
    averager.addFrame({s.position, s.velocity, s.radius});
    particleFrames += s.header.particleCount;
    progress.update(static_cast<double>(averager.frames()), static_cast<double>(averager.frames()),
                    "t = " + std::to_string(s.header.time_s) + " s");
  }
  if (averager.frames() == 0) throw ProtocolError(source->describe() + ": the stream ended without any frame");

  const AverageSums sums = averager.sums();
  requireDefinedPixels(mapsFromSums(grid, slice, sums), source->describe(), averager.frames());
  writeAverages(out, scene, env.provenance(), grid, slice, sums, StudyRecord::ofMember(member));
  out.commit();

  progress.finish(static_cast<double>(averager.frames()));
  std::printf("average: %llu frames, %llu particle-frames (%llu outside the map grid), %.2f s -> %s\n",
              static_cast<unsigned long long>(averager.frames()), static_cast<unsigned long long>(particleFrames),
              static_cast<unsigned long long>(averager.outsideGrid()), progress.elapsed_s(), outPath.c_str());
  printMaps(mapsFromSums(grid, slice, sums));
}

void run(StageEnv& env) {
  if (env.args().count("merge"))
    merge(env);
  else
    average(env);
}

}  // namespace

StageDefinition averageStage() {
  StageDefinition d;
  d.name = "average";
  d.description = "frame- and particle-based time-averaged velocity maps (paper eq 1-6)";
  d.addOptions = addOptions;
  d.run = run;
  d.usesThreads = true;
  d.inputFileOptions = {"from", "merge", "restart"};
  return d;
}

}  // namespace fbmr
