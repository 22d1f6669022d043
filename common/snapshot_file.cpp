#include "common/snapshot_file.h"

#include <algorithm>
#include <optional>

#include "common/errors.h"
#include "common/format.h"
#include "common/scene.h"

namespace fbmr {

// ------------------------------------------------------------------------------------------
namespace {
// Dimension scales (docs/formats.md, "Dimensions"): axis 0 of a group's growing datasets is the
// coordinate `rows` (time, or window), then particle (index = id: messages list particles in id
// order) and component.
void labelParticleVectors(hid_t group, hsize_t particles, const std::vector<std::string>& vectors,
                          const std::string& rows) {
  h5::makeDimensionScale(group, rows);
  h5::writeIndexScale(group, "particle", particles);
  h5::writeComponentScale(group);
  for (const auto& v : vectors) h5::attachDimensionScales(group, v, {rows, "particle", "component"});
}

void labelMrWindows(hid_t group, hsize_t particles) {
  labelParticleVectors(group, particles, {"position"}, "time");
  for (const char* perSample : {"window_start", "window_index", "sample_index"})
    h5::attachDimensionScales(group, perSample, {"time"});
  h5::makeDimensionScale(group, "window");
  h5::attachDimensionScales(group, "velocity", {"window", "particle", "component"});
}

// The diagnostics' column `time`, where there is one, is the coordinate of the others.
void labelDiagnosticsByTime(hid_t group, std::span<const DiagnosticValue> columns) {
  const auto isTime = [](const DiagnosticValue& c) { return c.name == "time"; };
  if (std::none_of(columns.begin(), columns.end(), isTime)) return;
  h5::makeDimensionScale(group, "time");
  for (const auto& c : columns)
    if (!isTime(c)) h5::attachDimensionScales(group, std::string(c.name), {"time"});
}
}  // namespace

struct SnapshotFileWriter::Datasets {
  std::optional<h5::AppendableDataset> frameTime, framePosition, frameVelocity;
  std::optional<h5::AppendableDataset> mrTime, mrWindow, mrSample, mrWindowStart, mrPosition, mrVelocity;
  std::optional<h5::AppendableDataset> mrVelocityWindow;  // the excitation number of each velocity row
  h5::Handle frames, mr, diagnostics;
  std::vector<h5::AppendableDataset> diagnosticColumns;
  std::vector<h5::AppendableDataset> frameFields;  // appendFrameFields, in its order
  std::uint64_t particles = 0, gasCells = 0;
};

SnapshotFileWriter::SnapshotFileWriter(const std::string& path, const Scene& scene, const Provenance& provenance,
                                       bool recordMr)
    : file_(path), recordMr_(recordMr), ds_(std::make_unique<Datasets>()) {
  h5::writeFormat(file_.root(), c_snapshotFormat);
  writeSceneAndProvenance(file_.root(), scene, provenance);
}

SnapshotFileWriter::~SnapshotFileWriter() = default;

void SnapshotFileWriter::continuesRun(const StreamPosition& from, double time_s, const std::string& checkpointPath) {
  continuesFrom_ = from;
  const hid_t root = file_.root();
  h5::writeAttribute(root, "continues_run_from_frame", static_cast<std::int64_t>(from.frames));
  h5::writeAttribute(root, "continues_run_from_mr_sample", static_cast<std::int64_t>(from.mrSamples));
  h5::writeAttribute(root, "continues_run_from_time_s", time_s);
  h5::writeAttribute(root, "continues_run_from_checkpoint", checkpointPath);
}

void SnapshotFileWriter::appendDiagnostics(std::span<const DiagnosticValue> row) {
  auto& d = *ds_;
  if (d.diagnosticColumns.empty()) {
    d.diagnostics = h5::createGroup(file_.root(), "diagnostics");
    for (const DiagnosticValue& c : row)
      d.diagnosticColumns.emplace_back(d.diagnostics.get(), std::string(c.name), std::vector<hsize_t>{},
                                       H5T_NATIVE_DOUBLE, std::string(c.unit));
    labelDiagnosticsByTime(d.diagnostics.get(), row);
  }
  if (row.size() != d.diagnosticColumns.size()) throw std::logic_error("diagnostic columns changed");
  for (std::size_t k = 0; k < row.size(); ++k) d.diagnosticColumns[k].append(&row[k].value);
}

void SnapshotFileWriter::writeGasGrid(const GasGridGeometry& g) {
  auto& d = *ds_;
  if (d.gasCells != 0) throw std::logic_error("the gas grid is written once");
  if (g.cells == 0 || g.points_m.size() % 3 != 0) throw std::logic_error("gas grid without cells or points");
  h5::Handle grid = h5::createGroup(file_.root(), "gas_grid");
  const hsize_t points = g.points_m.size() / 3;
  h5::writeDoubles(grid.get(), "points", {points, 3}, g.points_m.data(), "m");
  h5::writeInts(grid.get(), "topology", {g.topology.size()}, g.topology.data(), "1");
  h5::writeIndexScale(grid.get(), "point", points);
  h5::writeComponentScale(grid.get());
  h5::attachDimensionScales(grid.get(), "points", {"point", "component"});
  h5::writeIndexScale(grid.get(), "entry", g.topology.size());
  h5::attachDimensionScales(grid.get(), "topology", {"entry"});
  h5::writeAttribute(grid.get(), "cells", static_cast<std::int64_t>(g.cells));
  h5::writeAttribute(grid.get(), "annuli", g.annuli);
  h5::writeAttribute(grid.get(), "layers", g.layers);
  h5::writeAttribute(grid.get(), "annulus_width_m", g.annulusWidth_m);
  h5::writeAttribute(grid.get(), "layer_height_m", g.layerHeight_m);
  d.gasCells = g.cells;
}

void SnapshotFileWriter::appendFrameFields(const std::vector<FrameField>& fields) {
  auto& d = *ds_;
  if (!d.frameTime) throw std::logic_error("frame fields follow their frame message");
  if (d.frameFields.empty()) {
    for (const FrameField& f : fields) {
      const hsize_t items = f.perCell ? d.gasCells : d.particles;
      if (items == 0) throw std::logic_error("per-cell frame field without a gas grid: " + f.name);
      std::vector<hsize_t> row{items};
      std::vector<std::string> dims{"time", f.perCell ? "cell" : "particle"};
      if (f.components == 3) {
        row.push_back(3);
        dims.emplace_back("component");
      }
      if (f.perCell && !h5::exists(d.frames.get(), "cell")) h5::writeIndexScale(d.frames.get(), "cell", d.gasCells);
      d.frameFields.emplace_back(d.frames.get(), f.name, row, H5T_NATIVE_DOUBLE, f.units);
      h5::attachDimensionScales(d.frames.get(), f.name, dims);
    }
  }
  if (fields.size() != d.frameFields.size()) throw std::logic_error("frame fields changed");
  for (std::size_t k = 0; k < fields.size(); ++k) {
    const FrameField& f = fields[k];
    const std::uint64_t items = f.perCell ? d.gasCells : d.particles;
    if (f.values.size() != items * static_cast<std::uint64_t>(f.components))
      throw std::logic_error("frame field " + f.name + ": wrong size");
    if (d.frameFields[k].rows() + 1 != d.frameTime->rows())
      throw std::logic_error("frame field " + f.name + ": one row per frame");
    d.frameFields[k].append(f.values.data());
  }
}

void SnapshotFileWriter::write(const SnapshotView& m) {
  const auto topic = static_cast<Topic>(m.header.topic);
  const hid_t root = file_.root();
  auto& d = *ds_;
  if (topic == Topic::checkpoint) {  // not recorded; what was recorded reaches the disk
    file_.flush();
    return;
  }
  if (topic != Topic::end) {
    const hsize_t n = m.header.particleCount;
    if (d.particles == 0) {
      d.particles = n;
      h5::Handle particles = h5::createGroup(root, "particles");
      if (m.radius.empty()) throw std::logic_error("first recorded message must carry radii");
      radius_.assign(m.radius.begin(), m.radius.end());
      h5::writeDoubles(particles.get(), "radius", {n}, radius_.data(), "m");
      h5::writeIndexScale(particles.get(), "particle", n);
      h5::attachDimensionScales(particles.get(), "radius", {"particle"});
    }
    if (n != d.particles)
      throw IoError(file_.path() + ": particle count changed from " + std::to_string(d.particles) + " to " +
                    std::to_string(n) + "; a recording holds one particle set");
    if (!m.radius.empty() && !std::equal(m.radius.begin(), m.radius.end(), radius_.begin()))
      throw IoError(file_.path() + ": particle radii changed during the run; a recording holds one set");
  }
  if (topic == Topic::frame) {
    if (!d.frameTime) {
      d.frames = h5::createGroup(root, "frames");
      d.frameTime.emplace(d.frames.get(), "time", std::vector<hsize_t>{}, H5T_NATIVE_DOUBLE, "s");
      d.framePosition.emplace(d.frames.get(), "position", std::vector<hsize_t>{d.particles, 3}, H5T_NATIVE_DOUBLE, "m");
      d.frameVelocity.emplace(d.frames.get(), "velocity", std::vector<hsize_t>{d.particles, 3}, H5T_NATIVE_DOUBLE,
                              "m/s");
      labelParticleVectors(d.frames.get(), d.particles, {"position", "velocity"}, "time");
    }
    d.frameTime->append(&m.header.time_s);
    d.framePosition->append(m.position.data());
    d.frameVelocity->append(m.velocity.data());
    if (d.frameTime->rows() % c_flushEveryFrames == 0) file_.flush();
    return;
  }
  if (topic == Topic::mr) {
    if (!recordMr_) return;
    if (!d.mrTime) {
      d.mr = h5::createGroup(root, "mr_windows");
      h5::writeAttribute(d.mr.get(), "samples_per_window", static_cast<std::int64_t>(m.header.samplesPerWindow));
      h5::writeAttribute(d.mr.get(), "sample_interval_s", m.header.sampleInterval_s);
      d.mrTime.emplace(d.mr.get(), "time", std::vector<hsize_t>{}, H5T_NATIVE_DOUBLE, "s");
      d.mrWindowStart.emplace(d.mr.get(), "window_start", std::vector<hsize_t>{}, H5T_NATIVE_DOUBLE, "s");
      d.mrWindow.emplace(d.mr.get(), "window_index", std::vector<hsize_t>{}, H5T_NATIVE_INT64, "1");
      d.mrSample.emplace(d.mr.get(), "sample_index", std::vector<hsize_t>{}, H5T_NATIVE_INT64, "1");
      d.mrPosition.emplace(d.mr.get(), "position", std::vector<hsize_t>{d.particles, 3}, H5T_NATIVE_DOUBLE, "m");
      d.mrVelocity.emplace(d.mr.get(), "velocity", std::vector<hsize_t>{d.particles, 3}, H5T_NATIVE_DOUBLE, "m/s");
      d.mrVelocityWindow.emplace(d.mr.get(), "window", std::vector<hsize_t>{}, H5T_NATIVE_INT64, "1");
      labelMrWindows(d.mr.get(), d.particles);
    }
    const std::int64_t window = m.header.windowIndex, sample = m.header.sampleIndex;
    if ((sample == 0) != !m.velocity.empty())
      throw std::logic_error("mr messages carry velocities exactly at a window's first sample");
    d.mrTime->append(&m.header.time_s);
    d.mrWindowStart->append(&m.header.windowStart_s);
    d.mrWindow->append(&window);
    d.mrSample->append(&sample);
    d.mrPosition->append(m.position.data());
    if (!m.velocity.empty()) {
      d.mrVelocity->append(m.velocity.data());
      d.mrVelocityWindow->append(&window);
    }
    return;
  }
  // end
  h5::Handle end = h5::createGroup(root, "end");
  // The stream's totals count from the run's start; a continuation holds what came after its restart.
  const StreamPosition& c = continuesFrom_;
  h5::writeAttribute(end.get(), "frames", static_cast<std::int64_t>(m.totals.frames - c.frames));
  h5::writeAttribute(end.get(), "mr_samples",
                     static_cast<std::int64_t>(recordMr_ ? m.totals.mrSamples - c.mrSamples : 0));
  h5::writeAttribute(end.get(), "mr_windows",
                     static_cast<std::int64_t>(recordMr_ ? m.totals.mrWindows - c.mrWindows : 0));
  h5::writeAttribute(end.get(), "mr_recorded", static_cast<std::int64_t>(recordMr_ ? 1 : 0));
  h5::writeAttribute(end.get(), "status", static_cast<std::int64_t>(m.totals.status));
  h5::writeAttribute(end.get(), "reason", std::string(m.endReason));
  if (m.totals.status == static_cast<std::uint32_t>(EndStatus::complete))
    file_.commit();
  else
    file_.keepIncomplete(incompleteRecordingPath(file_.path()));
}

// ------------------------------------------------------------------------------------------
struct SnapshotFileReader::State {
  h5::Handle file;
  std::vector<Topic> topics;
  std::vector<double> radius;
  std::uint64_t particles = 0;
  // frames
  h5::Handle framePosition, frameVelocity;
  std::vector<double> frameTime;
  // mr
  bool hasMr = false;
  h5::Handle mrPosition, mrVelocity;
  std::vector<double> mrTime, mrWindowStart;
  std::vector<std::int64_t> mrWindow, mrSample;
  std::uint32_t samplesPerWindow = 0;
  double sampleInterval_s = 0;
  // end
  EndTotals totals;
  std::string reason;
  // cursors
  std::size_t nextFrame = 0, nextMr = 0, nextMrVelocity = 0;
  bool endSent = false;
  std::optional<StreamChecker> checker;

  bool wants(Topic t) const { return std::find(topics.begin(), topics.end(), t) != topics.end(); }
};

namespace {
void expectShape(const std::string& path, const std::string& name, const std::vector<hsize_t>& actual,
                 const std::vector<hsize_t>& expected, bool atLeastRows = false) {
  if (actual == expected) return;
  if (atLeastRows && actual.size() == expected.size() && !actual.empty() && actual[0] >= expected[0] &&
      std::equal(actual.begin() + 1, actual.end(), expected.begin() + 1))
    return;
  auto show = [](const std::vector<hsize_t>& v) {
    std::string s = "(";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
    return s + ")";
  };
  throw IoError(path + ": dataset '" + name + "' has shape " + show(actual) + ", expected " + show(expected));
}

hsize_t rowsOf(hid_t root, const std::string& name, const std::string& path) {
  return h5::exists(root, name) ? h5::shapeOf(root, name, path).at(0) : 0;
}
}  // namespace

std::string incompleteRecordingPath(const std::string& path) {
  const std::string stem = isHdf5Path(path) ? path.substr(0, path.rfind('.')) : path;
  return stem + ".partial.h5";
}

// The totals: from /end; a recording whose writer was killed has none, and holds what its
// datasets hold (the writer flushes every few frames).
void SnapshotFileReader::readTotals(bool complete, bool& mrRecorded) {
  auto& s = *state_;
  const hid_t root = s.file.get();
  const std::string& path = path_;
  if (complete || h5::exists(root, "end")) {
    h5::Handle end = h5::openGroup(root, "end", path);
    s.totals.frames = static_cast<std::uint64_t>(h5::readIntAttribute(end.get(), "frames", path + ": /end"));
    s.totals.mrSamples = static_cast<std::uint64_t>(h5::readIntAttribute(end.get(), "mr_samples", path + ": /end"));
    s.totals.mrWindows = static_cast<std::uint64_t>(h5::readIntAttribute(end.get(), "mr_windows", path + ": /end"));
    s.totals.status = static_cast<std::uint32_t>(h5::readIntAttribute(end.get(), "status", path + ": /end"));
    s.reason = h5::readStringAttribute(end.get(), "reason", path + ": /end");
    mrRecorded = h5::readIntAttribute(end.get(), "mr_recorded", path + ": /end") == 1;
  } else {
    s.totals.frames = std::min({rowsOf(root, "frames/time", path), rowsOf(root, "frames/position", path),
                                rowsOf(root, "frames/velocity", path)});
    s.totals.mrSamples = std::min(rowsOf(root, "mr_windows/time", path), rowsOf(root, "mr_windows/position", path));
    mrRecorded = h5::exists(root, "mr_windows");
    s.reason = "its writer was killed";
  }
  if (complete) return;
  // Keep whole windows only: a window cut short gives no k-space line.
  if (s.totals.mrSamples > 0) {
    h5::Handle g = h5::openGroup(root, "mr_windows", path);
    const auto perWindow = static_cast<std::uint64_t>(h5::readIntAttribute(g.get(), "samples_per_window", path));
    auto sample = h5::readInts(root, "mr_windows/sample_index", path);
    std::uint64_t m = std::min<std::uint64_t>(s.totals.mrSamples, sample.size());
    while (m > 0 && static_cast<std::uint64_t>(sample[m - 1]) + 1 != perWindow) --m;
    s.totals.mrSamples = m;
    s.totals.mrWindows = static_cast<std::uint64_t>(std::count(sample.begin(), sample.begin() + m, 0));
  }
}

SnapshotFileReader::SnapshotFileReader(const std::string& path, std::vector<Topic> topics, const ReplayOptions& replay)
    : path_(path), state_(std::make_unique<State>()) {
  auto& s = *state_;
  s.topics = std::move(topics);
  s.file = h5::openFormatted(path, c_snapshotFormat, true);
  const hid_t root = s.file.get();
  const bool complete = h5::readIntAttribute(root, "complete", path) == 1;
  bool mrRecorded = false;
  readTotals(complete, mrRecorded);
  if (!complete) {
    const std::string holds = "incomplete recording (" + s.reason + "): it holds " + std::to_string(s.totals.frames) +
                              " frames and " + std::to_string(s.totals.mrSamples) + " mr samples in " +
                              std::to_string(s.totals.mrWindows) + " whole windows";
    if (!replay.acceptPartial) throw IoError(path + ": " + holds + "; replay it with --accept-partial");
    if (replay.log) replay.log(path + ": " + holds + " (--accept-partial: replaying what it holds)");
    s.totals.status = static_cast<std::uint32_t>(EndStatus::complete);  // the end of what it holds
    s.reason = "partial recording";
  }
  if (h5::hasAttribute(root, "continues_run_from_frame")) {
    const double from_s = h5::readDoubleAttribute(root, "continues_run_from_time_s", path);
    const std::string holds = "continues a resumed run from t = " + formatted("%g", from_s) + " s (" +
                              h5::readStringAttribute(root, "continues_run_from_checkpoint", path) +
                              "): it holds only the " + std::to_string(s.totals.frames) +
                              " frames after the restart, not the whole run";
    if (!replay.acceptPartial) throw IoError(path + ": " + holds + "; replay it with --accept-partial");
    if (replay.log) replay.log(path + ": " + holds + " (--accept-partial: replaying what it holds)");
  }

  if (s.totals.frames > 0 || s.totals.mrSamples > 0) {
    s.radius = h5::readDoubles(root, "particles/radius", path);
    s.particles = s.radius.size();
  }
  const hsize_t n = s.particles;
  if (s.totals.frames > 0) {
    s.frameTime = h5::readDoubles(root, "frames/time", path);
    if (!complete) s.frameTime.resize(std::min<std::size_t>(s.frameTime.size(), s.totals.frames));
    const hsize_t f = s.frameTime.size();
    if (f != s.totals.frames)
      throw IoError(path + ": /frames/time has " + std::to_string(f) + " frames, /end says " +
                    std::to_string(s.totals.frames));
    expectShape(path, "/frames/position", h5::shapeOf(root, "frames/position", path), {f, n, 3}, !complete);
    expectShape(path, "/frames/velocity", h5::shapeOf(root, "frames/velocity", path), {f, n, 3}, !complete);
    s.framePosition = h5::Handle(H5Dopen2(root, "frames/position", H5P_DEFAULT));
    s.frameVelocity = h5::Handle(H5Dopen2(root, "frames/velocity", H5P_DEFAULT));
  }
  if (s.wants(Topic::mr) && !mrRecorded)
    throw IoError(path + ": has no mr windows (record with simulate --record-mr to replay them)");
  if (s.wants(Topic::mr) && s.totals.mrSamples > 0) {
    s.hasMr = true;
    h5::Handle g = h5::openGroup(root, "mr_windows", path);
    s.samplesPerWindow = static_cast<std::uint32_t>(h5::readIntAttribute(g.get(), "samples_per_window", path));
    s.sampleInterval_s = h5::readDoubleAttribute(g.get(), "sample_interval_s", path);
    s.mrTime = h5::readDoubles(root, "mr_windows/time", path);
    s.mrWindowStart = h5::readDoubles(root, "mr_windows/window_start", path);
    s.mrWindow = h5::readInts(root, "mr_windows/window_index", path);
    s.mrSample = h5::readInts(root, "mr_windows/sample_index", path);
    if (!complete)
      for (auto* v : {&s.mrTime, &s.mrWindowStart}) v->resize(std::min<std::size_t>(v->size(), s.totals.mrSamples));
    if (!complete)
      for (auto* v : {&s.mrWindow, &s.mrSample}) v->resize(std::min<std::size_t>(v->size(), s.totals.mrSamples));
    const hsize_t m = s.mrTime.size();
    if (m != s.totals.mrSamples || s.mrWindowStart.size() != m || s.mrWindow.size() != m || s.mrSample.size() != m)
      throw IoError(path + ": /mr_windows index datasets disagree with /end (" + std::to_string(s.totals.mrSamples) +
                    " samples)");
    const auto windowsWithVelocity = static_cast<hsize_t>(std::count(s.mrSample.begin(), s.mrSample.end(), 0));
    expectShape(path, "/mr_windows/position", h5::shapeOf(root, "mr_windows/position", path), {m, n, 3}, !complete);
    expectShape(path, "/mr_windows/velocity", h5::shapeOf(root, "mr_windows/velocity", path),
                {windowsWithVelocity, n, 3}, !complete);
    s.mrPosition = h5::Handle(H5Dopen2(root, "mr_windows/position", H5P_DEFAULT));
    s.mrVelocity = h5::Handle(H5Dopen2(root, "mr_windows/velocity", H5P_DEFAULT));
  }
  std::vector<Topic> checked = s.topics;
  checked.push_back(Topic::end);
  s.checker.emplace(path, checked);
  if (replay.resumeAt) skipTo(*replay.resumeAt);
}

// A replay resumed from a saved state starts where that state's stream position says.
void SnapshotFileReader::skipTo(const StreamPosition& next) {
  auto& s = *state_;
  if (next.frames > s.frameTime.size() || (s.hasMr && next.mrSamples > s.mrTime.size()))
    throw IoError(path_ + ": the restarted state continues the stream after " + std::to_string(next.frames) +
                  " frames and " + std::to_string(next.mrSamples) + " mr samples; the recording holds fewer");
  if (s.wants(Topic::frame)) s.nextFrame = next.frames;
  if (s.hasMr) {
    s.nextMr = next.mrSamples;
    s.nextMrVelocity = static_cast<std::size_t>(std::count(s.mrSample.begin(), s.mrSample.begin() + s.nextMr, 0));
  }
  StreamPosition checked = next;
  checked.checkpoints = 0;  // a recording holds no checkpoint messages
  s.checker->resumeAt(checked);
}

SnapshotFileReader::~SnapshotFileReader() = default;

std::string SnapshotFileReader::sceneToml() const { return readSceneToml(state_->file.get(), path_); }

bool SnapshotFileReader::next(Snapshot& out) {
  auto& s = *state_;
  if (s.endSent) return false;
  const bool frameLeft = s.wants(Topic::frame) && s.nextFrame < s.frameTime.size();
  const bool mrLeft = s.hasMr && s.nextMr < s.mrTime.size();
  out.position.clear();
  out.velocity.clear();
  out.radius.clear();
  out.endReason.clear();
  MessageHeader h;
  h.particleCount = s.particles;
  const std::size_t n3 = 3 * s.particles;
  if (frameLeft && (!mrLeft || s.frameTime[s.nextFrame] <= s.mrTime[s.nextMr])) {
    const std::size_t i = s.nextFrame++;
    h.topic = static_cast<std::uint16_t>(Topic::frame);
    h.sequence = i;
    h.time_s = s.frameTime[i];
    h.fields = fieldPosition | fieldVelocity | fieldRadius;
    out.position.resize(n3);
    out.velocity.resize(n3);
    h5::readRow(s.framePosition.get(), i, H5T_NATIVE_DOUBLE, out.position.data(), path_ + ": /frames/position");
    h5::readRow(s.frameVelocity.get(), i, H5T_NATIVE_DOUBLE, out.velocity.data(), path_ + ": /frames/velocity");
    out.radius = s.radius;
  } else if (mrLeft) {
    const std::size_t i = s.nextMr++;
    h.topic = static_cast<std::uint16_t>(Topic::mr);
    h.sequence = i;
    h.time_s = s.mrTime[i];
    h.windowIndex = static_cast<std::uint32_t>(s.mrWindow[i]);
    h.sampleIndex = static_cast<std::uint32_t>(s.mrSample[i]);
    h.samplesPerWindow = s.samplesPerWindow;
    h.windowStart_s = s.mrWindowStart[i];
    h.sampleInterval_s = s.sampleInterval_s;
    h.fields = fieldPosition;
    out.position.resize(n3);
    h5::readRow(s.mrPosition.get(), i, H5T_NATIVE_DOUBLE, out.position.data(), path_ + ": /mr_windows/position");
    if (h.sampleIndex == 0) {
      h.fields |= fieldVelocity | fieldRadius;
      out.velocity.resize(n3);
      h5::readRow(s.mrVelocity.get(), s.nextMrVelocity++, H5T_NATIVE_DOUBLE, out.velocity.data(),
                  path_ + ": /mr_windows/velocity");
      out.radius = s.radius;
    }
  } else {
    h.topic = static_cast<std::uint16_t>(Topic::end);
    h.sequence = 0;
    out.totals = s.totals;
    out.endReason = s.reason;
    s.endSent = true;
  }
  out.header = h;
  return !s.checker->accept(out);
}

}  // namespace fbmr
