#include "mrsim/acquisition_state.h"

#include "common/checkpoint_file.h"
#include "common/errors.h"
#include "common/provenance.h"

namespace fbmr::mr {

// Reaches the acquisition's private members for its checkpoint (declared a friend there).
struct AcquisitionStateAccess {
  static void write(hid_t g, const Acquisition& a);
  static void read(hid_t g, const std::string& path, Acquisition& a);
};

namespace {

using Dims = std::vector<hsize_t>;

struct StatField {
  const char* name;
  std::uint64_t AcquisitionStats::*field;
};
constexpr StatField c_statFields[] = {
    {"excitations", &AcquisitionStats::excitations},
    {"particle_excitations", &AcquisitionStats::particleExcitations},
    {"contributing", &AcquisitionStats::contributing},
    {"dropped_jump", &AcquisitionStats::droppedJump},
    {"dropped_coil_crossing", &AcquisitionStats::droppedCoilCrossing},
    {"outside_coil", &AcquisitionStats::outsideCoil},
    {"particle_intervals", &AcquisitionStats::particleIntervals},
};

std::vector<double> readSized(hid_t g, const char* name, std::size_t size, bool emptyAllowed, const std::string& path) {
  auto v = h5::readDoubles(g, name, path);
  if (v.size() != size && !(emptyAllowed && v.empty()))
    throw IoError(path + ": /acquisition/" + name + " holds " + std::to_string(v.size()) +
                  " values, the scene's grid needs " + std::to_string(size));
  return v;
}

}  // namespace

void AcquisitionStateAccess::write(hid_t g, const Acquisition& a) {
  for (const auto& f : c_statFields) h5::writeAttribute(g, f.name, static_cast<std::int64_t>(a.stats_.*f.field));
  h5::writeAttribute(g, "ignored_windows", static_cast<std::int64_t>(a.ignoredWindows_));
  h5::writeAttribute(g, "last_window", static_cast<std::int64_t>(a.window_));
  h5::writeAttribute(g, "started", static_cast<std::int64_t>(a.started_ ? 1 : 0));
  const KSpace& k = a.kspace_;
  const Dims cube{c_flowCount, static_cast<hsize_t>(k.nz), static_cast<hsize_t>(k.nx)};
  h5::writeDoubles(g, "kspace_re", cube, k.re.data(), "m^3");
  h5::writeDoubles(g, "kspace_im", cube, k.im.data(), "m^3");
  h5::writeInts(g, "line_visits", {static_cast<hsize_t>(k.nz)}, k.visits.data(), "1");
  h5::writeDoubles(g, "flow_gradient_t_m", {c_flowCount}, k.flowGradient_T_m.data(), "T/m");
  h5::writeDoubles(g, "signal_weight", {a.stats_.signalWeight.size()}, a.stats_.signalWeight.data(), "m^3");
  h5::writeDoubles(g, "aliased_weight", {a.stats_.aliasedWeight.size()}, a.stats_.aliasedWeight.data(), "m^3");
}

void AcquisitionStateAccess::read(hid_t g, const std::string& path, Acquisition& a) {
  const std::string where = path + ": /acquisition";
  auto count = [&](const char* name) {
    const std::int64_t v = h5::readIntAttribute(g, name, where);
    if (v < 0) throw IoError(where + ": attribute " + name + " = " + std::to_string(v) + " is negative");
    return static_cast<std::uint64_t>(v);
  };
  KSpace& k = a.kspace_;
  const std::size_t cube = k.re.size(), pixels = static_cast<std::size_t>(k.nx) * k.nz;
  k.re = readSized(g, "kspace_re", cube, false, path);
  k.im = readSized(g, "kspace_im", cube, false, path);
  const auto visits = h5::readInts(g, "line_visits", path);
  if (visits.size() != k.visits.size()) throw IoError(where + "/line_visits does not hold nz values");
  k.visits = visits;
  const auto flows = readSized(g, "flow_gradient_t_m", c_flowCount, false, path);
  for (int f = 0; f < c_flowCount; ++f)
    if (flows[f] != k.flowGradient_T_m[f]) throw IoError(where + "/flow_gradient_t_m differs from the scene's");
  for (const auto& f : c_statFields) a.stats_.*f.field = count(f.name);
  a.stats_.signalWeight = readSized(g, "signal_weight", pixels, true, path);
  a.stats_.aliasedWeight = readSized(g, "aliased_weight", pixels, true, path);
  a.ignoredWindows_ = count("ignored_windows");
  a.window_ = static_cast<std::uint32_t>(count("last_window"));
  a.started_ = count("started") == 1;
}

void saveAcquisitionState(const std::string& path, const Acquisition& acquisition, const Scene& scene,
                          const Provenance& provenance, const StreamPosition& position) {
  if (acquisition.insideWindow())
    throw ProtocolError(path +
                        ": a checkpoint message arrived inside an mr window (the publisher must not send one there)");
  h5::OutputFile out(path);
  h5::writeFormat(out.root(), c_acquisitionStateFormat);
  writeSceneAndProvenance(out.root(), scene, provenance);
  writeStreamPosition(out.root(), position);
  {
    h5::Handle g = h5::createGroup(out.root(), "acquisition");
    AcquisitionStateAccess::write(g.get(), acquisition);
  }
  commitCheckpoint(out);
}

StreamPosition loadAcquisitionState(const std::string& path, const Scene& scene, Acquisition& acquisition) {
  h5::Handle f = h5::openFormatted(path, c_acquisitionStateFormat);
  checkSameScene(f.get(), scene, path);
  const auto position = readStreamPosition(f.get(), path);
  if (!position) throw IoError(path + ": mrsim state without /stream");
  h5::Handle g = h5::openGroup(f.get(), "acquisition", path);
  AcquisitionStateAccess::read(g.get(), path, acquisition);
  return *position;
}

AcquisitionCheckpoints::AcquisitionCheckpoints(const StageEnv& env, const Scene& scene)
    : env_(env), scene_(scene), restartPath_(restartFileOf(env, c_acquisitionStateFormat)) {
  savePath_ = checkpointPathOf(env);
  if (restartPath_.empty()) return;
  h5::Handle f = h5::openFormatted(restartPath_, c_acquisitionStateFormat);
  checkSameScene(f.get(), scene, restartPath_);
  resumeAt_ = readStreamPosition(f.get(), restartPath_);
  if (!resumeAt_) throw IoError(restartPath_ + ": mrsim state without /stream");
}

void AcquisitionCheckpoints::restore(Acquisition& acquisition) const {
  if (restartPath_.empty()) return;
  loadAcquisitionState(restartPath_, scene_, acquisition);
  env_.log("restarted from " + restartPath_ + " (checkpoint " + std::to_string(resumeAt_->checkpoints) + ", " +
           std::to_string(acquisition.done()) + " excitations acquired)");
}

void AcquisitionCheckpoints::save(const Acquisition& acquisition, const Snapshot& m) const {
  env_.log(timedCheckpoint(m.checkpoint.next, m.header.time_s, savePath_, [&] {
    saveAcquisitionState(savePath_, acquisition, scene_, env_.provenance(), m.checkpoint.next);
  }));
}

}  // namespace fbmr::mr
