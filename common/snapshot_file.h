// Recordings of the stream in HDF5 (docs/formats.md):
//   /scene, /provenance                 what produced it
//   /particles/radius      (N)          m
//   /frames/time           (F)          s
//   /frames/position       (F, N, 3)    m
//   /frames/velocity       (F, N, 3)    m/s
//   /mr_windows/time, window_index, sample_index, window_start   (S)   only with --record-mr
//   /mr_windows/position   (S, N, 3)    m
//   /mr_windows/velocity   (W, N, 3)    m/s, at each window's first sample
//   /diagnostics/<name>    (D)          run diagnostics (DEM: kinetic energy, overlap, ...), optional
//   /mr_windows/window     (W)          the excitation number of each velocity row
//   /frames/<field>        (F, N, 3), (F, C) or (F, C, 3)   per-frame fields a scene asks for
//                                       (output.frames.*: angular velocity, forces, gas cells), optional
//   /gas_grid/points (P, 3), /gas_grid/topology (T)   the gas cells' corners, with the gas fields
//   particle (N), component ("x", "y", "z") in each group: with time and window, the dimension
//   scales of the group's datasets (docs/formats.md, "Dimensions")
//   /end (attributes frames, mr_samples, mr_windows, status, reason)
// Root attributes: format = "fluidbed-mr snapshots", format_version, complete.
// Replaying a recording yields exactly the messages that were published, in per-topic order.
//
// A run cut short keeps what it recorded (docs/formats.md): stopped by a signal or an error, the
// recording is closed with /end status = aborted and its reason, complete = 0, and renamed
// run.h5 -> run.partial.h5 (never the name of a complete recording); a killed run leaves
// run.h5.partial, flushed every c_flushEveryFrames frames and at every checkpoint message.
// Readers refuse both unless told to accept a partial recording, and then say what it holds:
// the frames and the whole mr windows (a window cut short is dropped).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "common/h5.h"
#include "common/message_io.h"
#include "common/provenance.h"

namespace fbmr {

class Scene;

inline constexpr h5::FileFormat c_snapshotFormat{"fluidbed-mr snapshots", 1, "snapshot recording"};
inline constexpr std::uint64_t c_flushEveryFrames = 16;

// run.h5 -> run.partial.h5: where a recording cut short by a signal or an error is kept.
std::string incompleteRecordingPath(const std::string& path);

// One per-frame field of a recording beyond the message's (docs/formats.md, "Recordings"):
// recorded with the frame just written, never published, so a replay does not see it.
struct FrameField {
  std::string name;  // the dataset /frames/<name>
  std::string units;
  bool perCell = false;            // over the gas cells (dimension `cell`), else over the particles in id order
  int components = 3;              // 1 (a scalar) or 3 (Cartesian x, y, z)
  std::span<const double> values;  // (N or C) x components
};

// The gas cells as XDMF cells (docs/formats.md, "Gas grid"): corner points (P x 3, m, Cartesian)
// and the mixed topology: per cell its XDMF type (c_xdmfWedge or c_xdmfHexahedron), then its
// corner indices (6 or 8), cells in the grid's flat order.
struct GasGridGeometry {
  std::vector<double> points_m;
  std::vector<std::int64_t> topology;
  std::uint64_t cells = 0;
  std::int64_t annuli = 0, layers = 0;
  double annulusWidth_m = 0.0, layerHeight_m = 0.0;
};
inline constexpr std::int64_t c_xdmfWedge = 8, c_xdmfHexahedron = 9;

// One column of a /diagnostics row: its name, its unit (the dataset's `units` attribute) and the
// row's value.
struct DiagnosticValue {
  std::string_view name, unit;
  double value;
};

struct ReplayOptions {
  std::optional<StreamPosition> resumeAt;       // replay from this stream position on (a restarted stage)
  bool acceptPartial = false;                   // replay an incomplete recording (else an IoError)
  std::function<void(const std::string&)> log;  // says what an accepted partial recording holds
};

// A MessageSink that records frames (and mr samples if recordMr) to PATH; the file appears
// under its name only when the end message (complete) has been written; an aborted end keeps it
// as incompleteRecordingPath(PATH). A checkpoint message is not recorded; it flushes what was.
class SnapshotFileWriter final : public MessageSink {
 public:
  SnapshotFileWriter(const std::string& path, const Scene& scene, const Provenance& provenance, bool recordMr);
  ~SnapshotFileWriter() override;
  void write(const SnapshotView& message) override;
  // Appends one row of run diagnostics (/diagnostics/<name>, one value per column); the columns
  // (names, units, order) must be the same on every call.
  void appendDiagnostics(std::span<const DiagnosticValue> row);
  // Appends one row of each field to /frames/<name>, after the frame message it belongs to; the
  // names, shapes and order must be the same on every call. Per-cell fields need writeGasGrid first.
  void appendFrameFields(const std::vector<FrameField>& fields);
  // The gas cells' geometry (/gas_grid), once.
  void writeGasGrid(const GasGridGeometry& grid);
  // Marks the recording as the continuation of a resumed run: it holds only what the stream
  // sends after `from` (the restart's stream position, at simulated time time_s), and its /end
  // counts only that part. Readers refuse it unless told to accept a partial file.
  void continuesRun(const StreamPosition& from, double time_s, const std::string& checkpointPath);

 private:
  struct Datasets;
  h5::OutputFile file_;
  bool recordMr_;
  std::unique_ptr<Datasets> ds_;
  std::vector<double> radius_;
  StreamPosition continuesFrom_;  // zero unless continuesRun() was called
};

// A MessageSource replaying a recording: validates format, version, completeness and shapes
// first, then yields frames and mr samples merged by time (frames first on a tie), then end.
class SnapshotFileReader final : public MessageSource {
 public:
  SnapshotFileReader(const std::string& path, std::vector<Topic> topics, const ReplayOptions& replay = {});
  ~SnapshotFileReader() override;
  bool next(Snapshot& out) override;
  std::string describe() const override { return path_; }
  // The effective scene of the run that was recorded.
  std::string sceneToml() const;

 private:
  void readTotals(bool complete, bool& mrRecorded);
  void skipTo(const StreamPosition& next);
  struct State;
  std::string path_;
  std::unique_ptr<State> state_;
};

}  // namespace fbmr
