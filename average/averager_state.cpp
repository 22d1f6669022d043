#include "average/averager_state.h"

#include <tuple>

#include "common/checkpoint_file.h"
#include "common/errors.h"
#include "common/provenance.h"

namespace fbmr {

// Reaches the averager's private sums for its checkpoint (declared a friend there).
struct AveragerStateAccess {
  // The dataset names of a channel's sums: a particle-sum channel keeps STEM_wv and STEM_w per
  // block, a voxel-mean channel its frame-mean sum and occupied frames (its per-block sums are one
  // frame's scratch, refilled by every frame). The names of the paper's methods' channels are those
  // of the checkpoints written before the averager was a composition, which therefore still load.
  static std::string stem(const Averager::Channel& c) {
    const char* kernel = c.kernel == SliceKernel::tophat ? "tophat" : "gauss";
    if (c.weight == ParticleWeight::volume)
      return c.kernel == SliceKernel::gaussian ? "vol" : std::string(kernel) + "_vol";
    return kernel;
  }
  static std::string voxelMeanPrefix(const Averager::Channel& c) {
    return c.kernel == SliceKernel::tophat && c.weight == ParticleWeight::one ? "" : stem(c) + "_";
  }
  static const char* weightUnits(const Averager::Channel& c) {
    return c.weight == ParticleWeight::volume ? "m^3" : "1";
  }
  static const char* weightedSumUnits(const Averager::Channel& c) {
    return c.weight == ParticleWeight::volume ? "m^4/s" : "m/s";
  }
  static void write(hid_t g, const Averager& a);
  static void read(hid_t g, const std::string& path, Averager& a);
};

namespace {

std::string methodList(const std::vector<AveragingMethod>& methods) {
  std::string s;
  for (AveragingMethod m : methods) s += (s.empty() ? "" : ",") + methodName(m);
  return s;
}

}  // namespace

void AveragerStateAccess::write(hid_t g, const Averager& a) {
  const hsize_t pixels = a.grid_.pixelCount(), blocks = a.blocks_.size();
  h5::writeAttribute(g, "frames", static_cast<std::int64_t>(a.frames_));
  h5::writeAttribute(g, "methods", methodList(a.methods_));
  std::vector<double> rows(blocks * pixels);
  for (std::size_t c = 0; c < a.channels_.size(); ++c) {
    const Averager::Channel& ch = a.channels_[c];
    if (ch.perFrame) {
      const std::string prefix = voxelMeanPrefix(ch);
      h5::writeDoubles(g, prefix + "frame_mean_sum", {pixels}, ch.meanSum.data(), "m/s");
      h5::writeDoubles(g, prefix + "occupied", {pixels}, ch.occupied.data(), "frames");
      continue;
    }
    for (auto [suffix, field, units] : {std::tuple{"_wv", &Averager::ChannelSums::wv, weightedSumUnits(ch)},
                                        std::tuple{"_w", &Averager::ChannelSums::w, weightUnits(ch)}}) {
      for (hsize_t b = 0; b < blocks; ++b) {
        const auto& sums = a.blocks_[b].channels[c].*field;
        std::copy(sums.begin(), sums.end(), rows.begin() + b * pixels);
      }
      h5::writeDoubles(g, stem(ch) + suffix, {blocks, pixels}, rows.data(), units);
    }
  }
  std::vector<std::int64_t> outside(blocks);
  for (hsize_t b = 0; b < blocks; ++b) outside[b] = static_cast<std::int64_t>(a.blocks_[b].outside);
  h5::writeInts(g, "outside", {blocks}, outside.data(), "1");
}

void AveragerStateAccess::read(hid_t g, const std::string& path, Averager& a) {
  const std::string where = path + ": /averager";
  const std::string methods = h5::readStringAttribute(g, "methods", where);
  if (methods != methodList(a.methods_))
    throw IoError(where + ": saved for --methods " + methods + ", this run asks for " + methodList(a.methods_));
  const hsize_t pixels = a.grid_.pixelCount();
  auto pixelArray = [&](const std::string& name) {
    auto v = h5::readDoubles(g, name, path);
    if (v.size() != pixels)
      throw IoError(where + "/" + name + " does not hold the grid's " + std::to_string(pixels) + " pixels");
    return v;
  };
  const auto outside = h5::readInts(g, "outside", path);
  const hsize_t blocks = outside.size();
  a.blocks_.assign(blocks, {});
  for (hsize_t b = 0; b < blocks; ++b) {
    a.blocks_[b].channels.resize(a.channels_.size());
    for (auto& ch : a.blocks_[b].channels)
      for (auto* v : {&ch.wv, &ch.w}) v->assign(pixels, 0.0);
    a.blocks_[b].outside = static_cast<std::uint64_t>(outside[b]);
  }
  for (std::size_t c = 0; c < a.channels_.size(); ++c) {
    const Averager::Channel& ch = a.channels_[c];
    if (ch.perFrame) {
      const std::string prefix = voxelMeanPrefix(ch);
      a.channels_[c].meanSum = pixelArray(prefix + "frame_mean_sum");
      a.channels_[c].occupied = pixelArray(prefix + "occupied");
      continue;
    }
    for (auto [suffix, field] :
         {std::pair{"_wv", &Averager::ChannelSums::wv}, std::pair{"_w", &Averager::ChannelSums::w}}) {
      const std::string name = stem(ch) + suffix;
      if (h5::shapeOf(g, name, path) != std::vector<hsize_t>{blocks, pixels})
        throw IoError(where + "/" + name + " is not (" + std::to_string(blocks) + ", " + std::to_string(pixels) + ")");
      const auto rows = h5::readDoubles(g, name, path);
      for (hsize_t b = 0; b < blocks; ++b)
        (a.blocks_[b].channels[c].*field).assign(rows.begin() + b * pixels, rows.begin() + (b + 1) * pixels);
    }
  }
  const std::int64_t frames = h5::readIntAttribute(g, "frames", where);
  if (frames < 0) throw IoError(where + ": frames = " + std::to_string(frames) + " is negative");
  a.frames_ = static_cast<std::uint64_t>(frames);
}

void saveAveragerState(const std::string& path, const Averager& averager, const Scene& scene,
                       const Provenance& provenance, const StreamPosition& position) {
  h5::OutputFile out(path);
  h5::writeFormat(out.root(), c_averagerStateFormat);
  writeSceneAndProvenance(out.root(), scene, provenance);
  writeStreamPosition(out.root(), position);
  {
    h5::Handle g = h5::createGroup(out.root(), "averager");
    AveragerStateAccess::write(g.get(), averager);
  }
  commitCheckpoint(out);
}

StreamPosition loadAveragerState(const std::string& path, const Scene& scene, Averager& averager) {
  h5::Handle f = h5::openFormatted(path, c_averagerStateFormat);
  checkSameScene(f.get(), scene, path);
  const auto position = readStreamPosition(f.get(), path);
  if (!position) throw IoError(path + ": average state without /stream");
  h5::Handle g = h5::openGroup(f.get(), "averager", path);
  AveragerStateAccess::read(g.get(), path, averager);
  return *position;
}

AveragerCheckpoints::AveragerCheckpoints(const StageEnv& env, const Scene& scene)
    : env_(env), scene_(scene), restartPath_(restartFileOf(env, c_averagerStateFormat)) {
  savePath_ = checkpointPathOf(env);
  if (restartPath_.empty()) return;
  h5::Handle f = h5::openFormatted(restartPath_, c_averagerStateFormat);
  checkSameScene(f.get(), scene, restartPath_);
  resumeAt_ = readStreamPosition(f.get(), restartPath_);
  if (!resumeAt_) throw IoError(restartPath_ + ": average state without /stream");
}

void AveragerCheckpoints::restore(Averager& averager) const {
  if (restartPath_.empty()) return;
  loadAveragerState(restartPath_, scene_, averager);
  env_.log("restarted from " + restartPath_ + " (checkpoint " + std::to_string(resumeAt_->checkpoints) + ", " +
           std::to_string(averager.frames()) + " frames averaged)");
}

void AveragerCheckpoints::save(const Averager& averager, const Snapshot& m) const {
  env_.log(timedCheckpoint(m.checkpoint.next, m.header.time_s, savePath_, [&] {
    saveAveragerState(savePath_, averager, scene_, env_.provenance(), m.checkpoint.next);
  }));
}

}  // namespace fbmr
