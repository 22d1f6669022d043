#include "simulate/dem/state_file.h"

#include "common/checkpoint_file.h"
#include "common/errors.h"
#include "common/h5.h"
#include "common/h5_rows.h"
#include "common/provenance.h"
#include "common/scene.h"
#include "common/snapshot_file.h"

namespace fbmr::dem {

namespace {

const char* const c_wallNames[wallCount] = {"cylinder", "plate", "lid"};

void writeVec(hid_t g, const std::string& name, const Vec3Array& a, const std::string& units) {
  h5::writeRows3(g, name, a.x, a.y, a.z, units);
}

Vec3Array readVec(hid_t g, const std::string& name, std::size_t n, const std::string& path) {
  Vec3Array a;
  h5::readRows3(g, name, n, path, a.x, a.y, a.z);
  return a;
}

// Dimension scales (docs/formats.md, "Dimensions"): a state file's per-particle datasets run over
// the simulation's rows (`row`, 0..N-1; /state/id names the particle of each row), the contact
// springs over `pair`, 3-vectors over `component` (the coupled part labels its own).
void labelRows(hid_t group, std::size_t rows, const std::vector<std::string>& scalars,
               const std::vector<std::string>& vectors) {
  h5::writeIndexScale(group, "row", rows);
  for (const auto& name : scalars) h5::attachDimensionScales(group, name, {"row"});
  if (vectors.empty()) return;
  h5::writeComponentScale(group);
  for (const auto& name : vectors) h5::attachDimensionScales(group, name, {"row", "component"});
}

void labelCheckpoint(hid_t g, std::size_t rows, std::size_t pairs) {
  std::vector<std::string> vectors{"accel1", "accel2", "vel1", "vel2", "alpha1", "alpha2"};
  for (int w = 0; w < wallCount; ++w) vectors.push_back(std::string("wall_spring_") + c_wallNames[w]);
  labelRows(g, rows, {}, vectors);
  h5::writeIndexScale(g, "pair", pairs);
  h5::attachDimensionScales(g, "pair_i", {"pair"});
  h5::attachDimensionScales(g, "pair_j", {"pair"});
  h5::attachDimensionScales(g, "pair_spring", {"pair", "component"});
}

h5::Handle openState(const std::string& path) { return h5::openFormatted(path, c_stateFormat); }

ParticleState readStateFile(const std::string& path, double density) {
  h5::Handle f = openState(path);
  const auto radius = h5::readDoubles(f.get(), "particles/radius", path);
  const std::size_t n = radius.size();
  if (n == 0) throw IoError(path + ": holds no particles");
  for (std::size_t i = 0; i < n; ++i)
    if (!(radius[i] > 0.0))
      throw IoError(path + ": particle " + std::to_string(i) + " has radius " + std::to_string(radius[i]));
  ParticleState s;
  s.initialise(radius, density);
  h5::Handle g = h5::openGroup(f.get(), "state", path);
  s.position = readVec(g.get(), "position", n, path);
  s.velocity = readVec(g.get(), "velocity", n, path);
  s.angularVelocity = readVec(g.get(), "angular_velocity", n, path);
  if (h5::exists(g.get(), "id")) {  // rows in the simulation's order; ids name the particles
    const auto ids = h5::readInts(g.get(), "id", path);
    if (ids.size() != n) throw IoError(path + ": /state/id does not have " + std::to_string(n) + " entries");
    std::vector<bool> seen(n, false);
    for (std::size_t i = 0; i < n; ++i) {
      if (ids[i] < 0 || static_cast<std::size_t>(ids[i]) >= n || seen[ids[i]])
        throw IoError(path + ": /state/id is not a permutation of 0.." + std::to_string(n - 1));
      seen[ids[i]] = true;
      s.id[i] = static_cast<std::uint32_t>(ids[i]);
    }
  }
  s.time_s = h5::readDoubleAttribute(f.get(), "time_s", path);
  return s;
}

ParticleState readRecordingLastFrame(const std::string& path, double density) {
  SnapshotFileReader reader(path, {Topic::frame});
  Snapshot s, last;
  bool any = false;
  while (reader.next(s)) {
    if (s.topic() != Topic::frame) continue;
    last = s;
    any = true;
  }
  if (!any) throw IoError(path + ": recording holds no frame to start from");
  const std::size_t n = last.radius.size();
  ParticleState st;
  st.initialise(last.radius, density);
  for (std::size_t i = 0; i < n; ++i) {
    st.position.x[i] = last.position[3 * i];
    st.position.y[i] = last.position[3 * i + 1];
    st.position.z[i] = last.position[3 * i + 2];
    st.velocity.x[i] = last.velocity[3 * i];
    st.velocity.y[i] = last.velocity[3 * i + 1];
    st.velocity.z[i] = last.velocity[3 * i + 2];
  }
  return st;
}

}  // namespace

void writeState(const std::string& path, const ParticleState& s, const Scene& scene, const Provenance& provenance,
                const DemSystem* system, const CheckpointPart* coupled, const StreamPosition* stream,
                const CheckpointPart* outputs, CheckpointPoint point) {
  h5::OutputFile out(path);
  writeState(out, s, scene, provenance, system, coupled, stream, outputs, point);
}

void writeState(h5::OutputFile& out, const ParticleState& s, const Scene& scene, const Provenance& provenance,
                const DemSystem* system, const CheckpointPart* coupled, const StreamPosition* stream,
                const CheckpointPart* outputs, CheckpointPoint point) {
  const hid_t root = out.root();
  h5::writeFormat(root, c_stateFormat);
  h5::writeAttribute(root, "time_s", s.time_s);
  writeSceneAndProvenance(root, scene, provenance);
  {
    h5::Handle particles = h5::createGroup(root, "particles");
    h5::writeDoubles(particles.get(), "radius", {s.size()}, s.radius.data(), "m");
    h5::Handle g = h5::createGroup(root, "state");
    writeVec(g.get(), "position", s.position, "m");
    writeVec(g.get(), "velocity", s.velocity, "m/s");
    writeVec(g.get(), "angular_velocity", s.angularVelocity, "rad/s");
    std::vector<std::int64_t> ids(s.id.begin(), s.id.end());
    h5::writeInts(g.get(), "id", {ids.size()}, ids.data(), "1");
    labelRows(particles.get(), s.size(), {"radius"}, {});
    labelRows(g.get(), s.size(), {"id"}, {"position", "velocity", "angular_velocity"});
  }
  if (system) {
    h5::Handle c = h5::createGroup(root, "checkpoint");
    const hid_t g = c.get();
    h5::writeAttribute(g, "step", static_cast<std::int64_t>(s.step));
    h5::writeAttribute(g, "history_depth", static_cast<std::int64_t>(s.historyDepth));
    h5::writeAttribute(g, "pair_block_rows", static_cast<std::int64_t>(s.pairBlockRows));
    h5::writeAttribute(g, "sorted_at_step", static_cast<std::int64_t>(s.sortedAtStep));
    h5::writeAttribute(g, "integrator", nameOf(c_integratorNames, system->config().integrator));
    h5::writeAttribute(g, "time_step_s", system->config().timeStep_s);
    writeVec(g, "accel1", s.accel1, "m/s^2");
    writeVec(g, "accel2", s.accel2, "m/s^2");
    writeVec(g, "vel1", s.vel1, "m/s");
    writeVec(g, "vel2", s.vel2, "m/s");
    writeVec(g, "alpha1", s.alpha1, "rad/s^2");
    writeVec(g, "alpha2", s.alpha2, "rad/s^2");
    const auto springs = system->neighbours().activeSprings();
    std::vector<std::int64_t> pi(springs.size()), pj(springs.size());
    std::vector<double> sp(3 * springs.size());
    for (std::size_t k = 0; k < springs.size(); ++k) {
      pi[k] = springs[k].i;
      pj[k] = springs[k].j;
      sp[3 * k] = springs[k].sx;
      sp[3 * k + 1] = springs[k].sy;
      sp[3 * k + 2] = springs[k].sz;
    }
    h5::writeInts(g, "pair_i", {pi.size()}, pi.data(), "1");
    h5::writeInts(g, "pair_j", {pj.size()}, pj.data(), "1");
    h5::writeDoubles(g, "pair_spring", {springs.size(), 3}, sp.data(), "m");
    const auto& contacts = system->contacts();
    for (int w = 0; w < wallCount; ++w)
      writeVec(g, std::string("wall_spring_") + c_wallNames[w], contacts.wallSpring[w], "m");
    labelCheckpoint(g, s.size(), springs.size());
    if (coupled) coupled->saveCheckpoint(h5::createGroup(g, c_checkpointPartGroup).get());
    if (outputs) outputs->saveCheckpoint(h5::createGroup(g, c_outputPartGroup).get());
  }
  if (stream) writeStreamPosition(root, *stream, point);
  if (system)
    commitCheckpoint(out);
  else
    out.commit();
}

ParticleState readInitialState(const std::string& path, double density) {
  h5::Handle f = h5::openForReading(path);
  const std::string format =
      h5::hasAttribute(f.get(), "format") ? h5::readStringAttribute(f.get(), "format", path) : "";
  f = h5::Handle();
  if (format == c_snapshotFormat.name) return readRecordingLastFrame(path, density);
  return readStateFile(path, density);
}

ParticleState readCheckpointState(const std::string& path, double density) {
  ParticleState s = readStateFile(path, density);
  h5::Handle f = openState(path);
  h5::Handle g = h5::openGroup(f.get(), "checkpoint", path);
  const std::size_t n = s.size();
  s.step = static_cast<std::uint64_t>(h5::readIntAttribute(g.get(), "step", path));
  s.historyDepth = static_cast<int>(h5::readIntAttribute(g.get(), "history_depth", path));
  if (h5::hasAttribute(g.get(), "pair_block_rows")) {  // (checkpoints before it: chosen again)
    const std::int64_t rows = h5::readIntAttribute(g.get(), "pair_block_rows", path);
    if (rows < 0 || static_cast<std::size_t>(rows) > n)
      throw IoError(path + ": /checkpoint pair_block_rows = " + std::to_string(rows) + " is not in 0.." +
                    std::to_string(n));
    s.pairBlockRows = static_cast<std::uint32_t>(rows);
  }
  s.sortedAtStep = s.step;
  if (h5::hasAttribute(g.get(), "sorted_at_step")) {
    const std::int64_t at = h5::readIntAttribute(g.get(), "sorted_at_step", path);
    if (at < 0 || static_cast<std::uint64_t>(at) > s.step)
      throw IoError(path + ": /checkpoint sorted_at_step = " + std::to_string(at) + " is not in 0.." +
                    std::to_string(s.step));
    s.sortedAtStep = static_cast<std::uint64_t>(at);
  }
  s.accel1 = readVec(g.get(), "accel1", n, path);
  s.accel2 = readVec(g.get(), "accel2", n, path);
  s.vel1 = readVec(g.get(), "vel1", n, path);
  s.vel2 = readVec(g.get(), "vel2", n, path);
  s.alpha1 = readVec(g.get(), "alpha1", n, path);
  s.alpha2 = readVec(g.get(), "alpha2", n, path);
  return s;
}

void restoreCheckpointPart(const std::string& path, CheckpointPart* coupled) {
  h5::Handle f = openState(path);
  h5::Handle g = h5::openGroup(f.get(), "checkpoint", path);
  if (h5::exists(g.get(), "fluid_state"))
    throw IoError(path +
                  ": a checkpoint of an older version (its gas and coupling state in one "
                  "/checkpoint/fluid_state vector; this version reads /checkpoint/coupling): rerun it from "
                  "its particle state (particles.from_file)");
  const std::string part = std::string("/checkpoint/") + c_checkpointPartGroup;
  const bool has = h5::exists(g.get(), c_checkpointPartGroup);
  if (coupled && !has)
    throw IoError(path + ": checkpoint of a DEM-only run (no " + part + "), but the scene has [fluid]");
  if (!coupled && has)
    throw IoError(path + ": checkpoint of a coupled run (it has " + part + "), but the scene has no [fluid]");
  if (coupled) coupled->restoreCheckpoint(h5::openGroup(g.get(), c_checkpointPartGroup, path).get(), path);
}

bool restoreOutputPart(const std::string& path, CheckpointPart& outputs) {
  h5::Handle f = openState(path);
  h5::Handle g = h5::openGroup(f.get(), "checkpoint", path);
  if (!h5::exists(g.get(), c_outputPartGroup)) return false;
  outputs.restoreCheckpoint(h5::openGroup(g.get(), c_outputPartGroup, path).get(), path);
  return true;
}

std::optional<StreamPosition> readCheckpointStream(const std::string& path) {
  h5::Handle f = openState(path);
  return readStreamPosition(f.get(), path);
}

void restoreCheckpoint(const std::string& path, DemSystem& system) {
  h5::Handle f = openState(path);
  h5::Handle g = h5::openGroup(f.get(), "checkpoint", path);
  const std::string integrator = h5::readStringAttribute(g.get(), "integrator", path);
  const std::string want = nameOf(c_integratorNames, system.config().integrator);
  if (integrator != want)
    throw IoError(path + ": checkpoint was made with integration.scheme = \"" + integrator +
                  "\", the scene asks for \"" + want + "\"");
  const double dt = h5::readDoubleAttribute(g.get(), "time_step_s", path);
  if (dt != system.config().timeStep_s)
    throw IoError(path + ": checkpoint time step " + std::to_string(dt) + " s differs from integration.time_step_s = " +
                  std::to_string(system.config().timeStep_s) + " (AB3 needs a constant step)");
  const auto pi = h5::readInts(g.get(), "pair_i", path);
  const auto pj = h5::readInts(g.get(), "pair_j", path);
  const auto sp = h5::readDoubles(g.get(), "pair_spring", path);
  if (pj.size() != pi.size() || sp.size() != 3 * pi.size())
    throw IoError(path + ": /checkpoint pair datasets disagree");
  std::vector<NeighbourList::SavedPair> saved(pi.size());
  for (std::size_t k = 0; k < pi.size(); ++k)
    saved[k] = {static_cast<std::uint32_t>(pi[k]), static_cast<std::uint32_t>(pj[k]), sp[3 * k], sp[3 * k + 1],
                sp[3 * k + 2]};
  system.rebuildNeighbours();
  system.mutableNeighbours().restoreSprings(saved);
  auto& contacts = system.contacts();
  contacts.resize(system.state().size());
  for (int w = 0; w < wallCount; ++w)
    contacts.wallSpring[w] =
        readVec(g.get(), std::string("wall_spring_") + c_wallNames[w], system.state().size(), path);
  contacts.wallSpringsChanged();
}

}  // namespace fbmr::dem
