#include "mrsim/mrsim_stage.h"

#include <algorithm>
#include <cstdio>
#include <iostream>

#include "common/checkpoint_file.h"
#include "common/errors.h"
#include "common/format.h"
#include "common/message_io.h"
#include "common/output_paths.h"
#include "common/progress.h"
#include "common/snapshot_values.h"
#include "mrsim/acquisition.h"
#include "mrsim/acquisition_state.h"
#include "mrsim/merge.h"
#include "mrsim/mr_file.h"
#include "mrsim/reconstruct.h"

namespace fbmr::mr {

namespace {

// Keys --reconstruct may override: they change the reconstruction, not what was acquired.
const std::vector<std::string> c_reconstructionKeys = {"mr.t2star", "mr.t2star_s", "mr.mask_threshold",
                                                       "mr.encoding_warn_fraction"};

using std::to_string;

void report(const StageEnv& env, const SequenceParams& p, const AcquisitionStats& s, const Reconstruction& r,
            const std::string& out) {
  const double pe = static_cast<double>(std::max<std::uint64_t>(s.particleExcitations, 1));
  env.log(to_string(s.excitations) + " excitations, " + to_string(s.particleExcitations) +
          " particle-excitations; dropped " + to_string(s.droppedJump) + " (" +
          formatted("%.3g", 100.0 * s.droppedJump / pe) + " %) for a jump within the window, " +
          to_string(s.droppedCoilCrossing) + " for crossing the coil region; " + to_string(s.outsideCoil) +
          " outside the coil");
  if (r.unvisitedLines > 0)
    env.log("warning: " + to_string(r.unvisitedLines) + " k-space lines were never acquired (left at zero)");
  if (r.nearLimitPixels > 0)
    env.log("warning: " + to_string(r.nearLimitPixels) + " of " + to_string(r.definedPixels) +
            " defined pixels read |v| above " + formatted("%.3g", p.encodingWarnFraction * r.encodingLimit_m_s) +
            " m/s, near the encoding limit (" + formatted("%.4g", r.encodingLimit_m_s) + " m/s)");
  if (r.aliasedPixels > 0)
    env.log("warning: ALIASED: " + to_string(r.aliasedPixels) + " of " + to_string(r.definedPixels) +
            " defined pixels get most of their signal from particles faster than the encoding limit " +
            formatted("%.4g", r.encodingLimit_m_s) + " m/s; their velocities are wrapped");
  std::cout << "mrsim: wrote " << out << ": mr_type map, " << r.definedPixels << " defined pixels, encoding limit "
            << r.encodingLimit_m_s << " m/s, near-limit pixels " << r.nearLimitPixels << ", aliased pixels "
            << r.aliasedPixels << ", dropped particle-excitations " << s.dropped() << std::endl;
}

// A map defined at no pixel is an empty result (every particle-excitation dropped, or masked out):
// refused before anything is written.
void requireDefinedPixels(const Reconstruction& r, const AcquisitionStats& s, const std::string& from) {
  if (r.definedPixels > 0) return;
  throw InputError(from + ": the mr_type map is defined at no pixel: " + to_string(s.dropped()) + " of " +
                   to_string(s.particleExcitations) + " particle-excitations dropped (" + to_string(s.droppedJump) +
                   " for a jump within the window, " + to_string(s.droppedCoilCrossing) +
                   " crossing the coil region), or all below mr.mask_threshold; nothing written");
}

void acquire(StageEnv& env) {
  const Scene scene = env.loadScene();
  if (!scene.hasTable("mr")) throw InputError(scene.source() + ": no [mr] table: the scene acquires nothing");
  const SequenceParams params = SequenceParams::fromScene(scene);
  const std::string from = env.required("from"), out = env.required("out");
  checkOutputPath({"--out", out}, {{"--from", from}});
  h5::OutputFile outFile(out);  // held from before the stream, so the acquisition has a place to go
  SourceOptions options;
  options.topics = {Topic::mr};
  options.timeout_s = env.args()["timeout-s"].as<double>();
  options.log = [&env](const std::string& line) { env.log(line); };
  const AcquisitionCheckpoints checkpoints(env, scene);
  if (checkpoints.wantsCheckpointMessages()) options.topics.push_back(Topic::checkpoint);
  options.resumeAt = checkpoints.resumeAt();
  options.acceptPartial = env.args().count("accept-partial") > 0;
  options.keysDir = streamKeysDir(env.args());
  options.maxPartBytes = streamPartLimitBytes(static_cast<std::uint64_t>(scene.getInt("particles.count")));
  env.warnUnreadSceneKeys(scene, {"mr", "slice", "map", "study"});
  auto source = openSource(from, options);
  Acquisition acquisition(params, source->describe());
  checkpoints.restore(acquisition);
  ProgressReporter progress("mrsim", "excitations", static_cast<double>(acquisition.required()), "excitations/s");
  Snapshot message;
  while (source->next(message)) {
    throwIfStopRequested("mrsim");
    if (message.topic() == Topic::checkpoint) checkpoints.save(acquisition, message);
    if (message.topic() != Topic::mr) continue;
    checkSnapshotValues(message.view(), source->describe());
    acquisition.add(message.view());
    if (message.header.sampleIndex + 1 == message.header.samplesPerWindow) {
      const auto done = static_cast<double>(acquisition.done());
      progress.update(done, done, to_string(message.header.particleCount) + " particles");
    }
  }
  acquisition.checkComplete();
  if (params.study.members > 1)
    env.log("member " + std::to_string(params.study.member) + " of " + std::to_string(params.study.members) +
            ": acquired excitations " + std::to_string(acquisition.share().first) + " to " +
            std::to_string(acquisition.share().end() - 1) + " of the " + std::to_string(params.scheduledExcitations()) +
            " scheduled");
  progress.finish(static_cast<double>(acquisition.done()));
  if (acquisition.ignoredWindows() > 0)
    env.log("ignored " + to_string(acquisition.ignoredWindows()) + " windows outside the " +
            to_string(acquisition.required()) + " the scene asks for");
  Reconstructor reconstructor(params);
  const Reconstruction result = reconstructor.run(acquisition.kspace(), acquisition.stats());
  requireDefinedPixels(result, acquisition.stats(), source->describe());
  writeResult(outFile, scene, env.provenance(), params, StudyRecord::ofMember(params.study), acquisition.kspace(),
              acquisition.stats(), result);
  report(env, params, acquisition.stats(), result, out);
}

// The --set overrides of a run that reconstructs stored k-space: reconstruction keys only.
std::vector<std::string> reconstructionOverrides(const StageEnv& env, const std::string& mode) {
  std::vector<std::string> overrides;
  if (env.args().count("set")) overrides = env.args()["set"].as<std::vector<std::string>>();
  for (const auto& o : overrides) {
    const std::string key = o.substr(0, o.find('='));
    if (std::find(c_reconstructionKeys.begin(), c_reconstructionKeys.end(), key) == c_reconstructionKeys.end())
      throw InputError("--set " + o + ": " + mode +
                       " can change only mr.t2star, mr.t2star_s, mr.mask_threshold and "
                       "mr.encoding_warn_fraction (the rest was fixed by the acquisition)");
  }
  return overrides;
}

void reconstructOnly(StageEnv& env) {
  const std::string in = env.args()["reconstruct"].as<std::string>(), out = env.required("out");
  checkOutputPath({"--out", out}, {{"--reconstruct", in}});
  h5::OutputFile outFile(out);
  if (env.args().count("scene")) throw InputError("--reconstruct takes the scene stored in " + in + "; drop --scene");
  const auto overrides = reconstructionOverrides(env, "--reconstruct");
  StoredAcquisition stored = readAcquisition(in);
  const Scene scene = Scene::fromString(stored.sceneToml, in + ":/scene", overrides);
  const SequenceParams params = SequenceParams::fromScene(scene);
  checkAcquisition(stored, params, in);
  Reconstructor reconstructor(params);
  const Reconstruction result = reconstructor.run(stored.kspace, stored.stats);
  requireDefinedPixels(result, stored.stats, in);
  writeResult(outFile, scene, env.provenance(), params, stored.study, stored.kspace, stored.stats, result);
  report(env, params, stored.stats, result, out);
}

void mergeMembers(StageEnv& env) {
  const auto paths = env.args()["merge"].as<std::vector<std::string>>();
  const std::string out = env.required("out");
  for (const char* flag : {"scene", "from", "reconstruct"})
    if (env.args().count(flag))
      throw InputError("--merge " + joined(paths) + ": a merge takes the scenes stored in its member files; drop --" +
                       flag);
  if (std::find(paths.begin(), paths.end(), out) != paths.end())
    throw InputError("--out " + out + " is one of the --merge inputs");
  std::vector<NamedPath> members;
  for (const auto& p : paths) members.push_back({"--merge", p});
  checkOutputPath({"--out", out}, members);
  h5::OutputFile outFile(out);
  const auto overrides = reconstructionOverrides(env, "--merge");
  const MergedAcquisition merged = mergeAcquisitions(paths);
  const StoredAcquisition& sum = merged.sum;
  const Scene scene = Scene::fromString(sum.sceneToml, merged.scenePath + ":/scene", overrides);
  const SequenceParams params = SequenceParams::fromScene(scene);
  if (!merged.missing.empty()) {
    const auto unvisited = std::count(sum.kspace.visits.begin(), sum.kspace.visits.end(), 0);
    const std::string what = merged.missingText + " missing: the merge holds " + std::to_string(sum.stats.excitations) +
                             " of the " + std::to_string(params.scheduledExcitations()) + " excitations scheduled; " +
                             std::to_string(unvisited) + " of " + std::to_string(sum.kspace.nz) +
                             " k-space lines never visited";
    if (!env.args().count("accept-partial"))
      throw InputError("--merge: " + what + " (pass --accept-partial to reconstruct a partial acquisition)");
    env.log("warning: partial acquisition: " + what);
  }
  env.log("merged members " + sum.study.describeHeld() + " of " + std::to_string(sum.study.members) + " from " +
          std::to_string(paths.size()) + " files");
  Reconstructor reconstructor(params);
  const Reconstruction result = reconstructor.run(sum.kspace, sum.stats);
  requireDefinedPixels(result, sum.stats, "--merge " + joined(paths));
  writeResult(outFile, scene, env.provenance(), params, sum.study, sum.kspace, sum.stats, result);
  report(env, params, sum.stats, result, out);
}

}  // namespace

StageDefinition mrsimStage() {
  StageDefinition d;
  d.name = "mrsim";
  d.description = "MR velocity-imaging acquisition of the particle stream: k-space, reconstruction, mr_type map";
  d.addOptions = [](cxxopts::Options& o) {
    o.add_options()("from", "mr stream endpoint (tcp://, ipc://) or recording (.h5)", cxxopts::value<std::string>())(
        "out", "output file (.h5)", cxxopts::value<std::string>())(
        "reconstruct", "rerun only the reconstruction from this mrsim output", cxxopts::value<std::string>())(
        "merge", "members' mrsim outputs to sum into one acquisition: --merge A.h5 B.h5 ...",
        cxxopts::value<std::vector<std::string>>())(
        "timeout-s", "longest silence on a live stream before giving up, s",
        cxxopts::value<double>()->default_value(formatNumber(SourceOptions{}.timeout_s)));
    addSubscriberCheckpointOptions(o);
    addAcceptPartialOption(o);
    addStreamKeysOption(o);
    o.parse_positional({"merge"});
  };
  d.usesThreads = true;
  d.inputFileOptions = {"from", "merge", "reconstruct", "restart"};
  d.run = [](StageEnv& env) {
    if (env.args().count("merge"))
      mergeMembers(env);
    else if (env.args().count("reconstruct"))
      reconstructOnly(env);
    else
      acquire(env);
  };
  return d;
}

}  // namespace fbmr::mr
