#include "average/averager_state.h"

#include "common/checkpoint_file.h"
#include "common/errors.h"
#include "common/provenance.h"

namespace fbmr {

// Reaches the averager's private sums for its checkpoint (declared a friend there).
struct AveragerStateAccess {
  using Sums = std::vector<double> Averager::BlockSums::*;
  struct BlockField {
    const char* name;
    Sums field;
    const char* units;
  };
  // The sums over all frames; frameW / frameWv are one frame's scratch, refilled by every frame.
  static constexpr BlockField c_blockFields[] = {{"tophat_wv", &Averager::BlockSums::tophatWv, "m/s"},
                                                 {"tophat_w", &Averager::BlockSums::tophatW, "1"},
                                                 {"gauss_wv", &Averager::BlockSums::gaussWv, "m/s"},
                                                 {"gauss_w", &Averager::BlockSums::gaussW, "1"},
                                                 {"vol_wv", &Averager::BlockSums::volWv, "m^4/s"},
                                                 {"vol_w", &Averager::BlockSums::volW, "m^3"}};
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
  h5::writeDoubles(g, "frame_mean_sum", {pixels}, a.frameMeanSum_.data(), "m/s");
  h5::writeDoubles(g, "occupied", {pixels}, a.occupied_.data(), "frames");
  std::vector<double> rows(blocks * pixels);
  for (const auto& f : c_blockFields) {
    for (hsize_t b = 0; b < blocks; ++b)
      std::copy(((a.blocks_[b]).*(f.field)).begin(), ((a.blocks_[b]).*(f.field)).end(), rows.begin() + b * pixels);
    h5::writeDoubles(g, f.name, {blocks, pixels}, rows.data(), f.units);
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
  auto pixelArray = [&](const char* name) {
    auto v = h5::readDoubles(g, name, path);
    if (v.size() != pixels) throw IoError(where + "/" + name + " does not hold the grid's " + std::to_string(pixels) + " pixels");
    return v;
  };
  a.frameMeanSum_ = pixelArray("frame_mean_sum");
  a.occupied_ = pixelArray("occupied");
  const auto outside = h5::readInts(g, "outside", path);
  const hsize_t blocks = outside.size();
  a.blocks_.assign(blocks, {});
  for (hsize_t b = 0; b < blocks; ++b) {
    a.blocks_[b].frameW.assign(pixels, 0.0);
    a.blocks_[b].frameWv.assign(pixels, 0.0);
    a.blocks_[b].outside = static_cast<std::uint64_t>(outside[b]);
  }
  for (const auto& f : c_blockFields) {
    if (h5::shapeOf(g, f.name, path) != std::vector<hsize_t>{blocks, pixels})
      throw IoError(where + "/" + f.name + " is not (" + std::to_string(blocks) + ", " + std::to_string(pixels) + ")");
    const auto rows = h5::readDoubles(g, f.name, path);
    for (hsize_t b = 0; b < blocks; ++b)
      (a.blocks_[b].*(f.field)).assign(rows.begin() + b * pixels, rows.begin() + (b + 1) * pixels);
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
