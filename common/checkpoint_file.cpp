#include "common/checkpoint_file.h"

#include <chrono>
#include <filesystem>
#include <map>
#include <sstream>

#include "common/errors.h"
#include "common/format.h"
#include "common/output_paths.h"
#include "common/provenance.h"
#include "common/scene.h"
#include "common/stage.h"

namespace fbmr {

void writeStreamPosition(hid_t root, const StreamPosition& p, CheckpointPoint point) {
  h5::Handle g = h5::createGroup(root, "stream");
  h5::writeAttribute(g.get(), "end_of_run", static_cast<std::int64_t>(point == CheckpointPoint::endOfRun ? 1 : 0));
  h5::writeAttribute(g.get(), "frames", static_cast<std::int64_t>(p.frames));
  h5::writeAttribute(g.get(), "mr_samples", static_cast<std::int64_t>(p.mrSamples));
  h5::writeAttribute(g.get(), "mr_windows", static_cast<std::int64_t>(p.mrWindows));
  h5::writeAttribute(g.get(), "checkpoints", static_cast<std::int64_t>(p.checkpoints));
}

std::optional<StreamPosition> readStreamPosition(hid_t root, const std::string& path) {
  if (!h5::exists(root, "stream")) return std::nullopt;
  h5::Handle g = h5::openGroup(root, "stream", path);
  const std::string where = path + ": /stream";
  auto count = [&](const char* name) {
    const std::int64_t v = h5::readIntAttribute(g.get(), name, where);
    if (v < 0) throw IoError(where + ": attribute " + name + " = " + std::to_string(v) + " is negative");
    return static_cast<std::uint64_t>(v);
  };
  return StreamPosition{count("frames"), count("mr_samples"), count("mr_windows"), count("checkpoints")};
}

bool isEndOfRunCheckpoint(hid_t root, const std::string& path) {
  if (!h5::exists(root, "stream")) return false;
  h5::Handle g = h5::openGroup(root, "stream", path);
  return h5::hasAttribute(g.get(), "end_of_run") &&
         h5::readIntAttribute(g.get(), "end_of_run", path + ": /stream") != 0;
}

std::string previousCheckpointPath(const std::string& path) {
  const std::filesystem::path p(path);
  return (p.parent_path() / (p.stem().string() + ".previous" + p.extension().string())).string();
}

namespace {
// Whether the checkpoint now at `path` was saved at the end of a run. A file that cannot be read
// counts as a message's checkpoint: it is kept as the previous one, as before this mark existed.
bool replacesEndOfRunCheckpoint(const std::string& path) {
  try {
    h5::Handle f = h5::openForReading(path);
    return isEndOfRunCheckpoint(f.get(), path);
  } catch (const std::exception&) {
    return false;
  }
}
}  // namespace

void commitCheckpoint(h5::OutputFile& out) {
  const std::string previous = previousCheckpointPath(out.path());
  if (std::filesystem::exists(out.path()) && !replacesEndOfRunCheckpoint(out.path())) {
    const std::string linking = previous + ".partial";
    std::error_code ec;
    std::filesystem::remove(linking, ec);
    std::filesystem::create_hard_link(out.path(), linking, ec);
    if (!ec) std::filesystem::rename(linking, previous, ec);
    if (ec) throw IoError(previous + ": cannot keep the previous checkpoint: " + ec.message());
  }
  out.commit();
}

namespace {
// Where a file was saved: after how many checkpoint messages, and whether at the end of a run.
struct SavedAt {
  std::uint64_t checkpoints = 0;
  bool endOfRun = false;
  bool atMessage(std::uint64_t n) const { return !endOfRun && checkpoints == n; }
  std::string said() const {
    return endOfRun ? "the end of a run after checkpoint " + std::to_string(checkpoints)
                    : "checkpoint " + std::to_string(checkpoints);
  }
};

SavedAt savedAt(const std::string& path, const h5::FileFormat& format) {
  h5::Handle f = h5::openFormatted(path, format);
  const auto p = readStreamPosition(f.get(), path);
  return {p ? p->checkpoints : 0, isEndOfRunCheckpoint(f.get(), path)};
}
}  // namespace

std::string chooseRestartFile(const std::string& path, std::optional<std::uint64_t> checkpoint,
                              const h5::FileFormat& format) {
  if (!checkpoint) return path;
  const SavedAt here = savedAt(path, format);
  if (here.atMessage(*checkpoint)) return path;
  const std::string previous = previousCheckpointPath(path);
  const std::optional<SavedAt> before =
      std::filesystem::exists(previous) ? std::optional(savedAt(previous, format)) : std::nullopt;
  if (before && before->atMessage(*checkpoint)) return previous;
  throw InputError("--restart-checkpoint " + std::to_string(*checkpoint) + ": " + path + " holds " + here.said() +
                   ", and " + previous + (before ? " holds " + before->said() : " is absent"));
}

std::string restartFileOf(const StageEnv& env, const h5::FileFormat& format) {
  const auto& a = env.args();
  if (!a.count("restart")) {
    if (a.count("restart-checkpoint")) throw InputError("--restart-checkpoint needs --restart FILE.h5");
    return "";
  }
  std::optional<std::uint64_t> n;
  if (a.count("restart-checkpoint")) {
    const int v = a["restart-checkpoint"].as<int>();
    if (v < 1) throw InputError("--restart-checkpoint " + std::to_string(v) + ": checkpoints count from 1");
    n = static_cast<std::uint64_t>(v);
  }
  return chooseRestartFile(a["restart"].as<std::string>(), n, format);
}

namespace {
// "table.key" -> "key = value" for every key line of an effective scene's TOML text.
std::map<std::string, std::string> keyLines(const std::string& toml) {
  std::map<std::string, std::string> out;
  std::istringstream in(toml);
  std::string line, table;
  while (std::getline(in, line)) {
    if (line.empty() || line.front() == '#') continue;
    if (line.front() == '[') {
      table = line.substr(1, line.find(']') - 1);
      continue;
    }
    const std::string key = line.substr(0, line.find_first_of(" ="));
    out[table.empty() ? key : table + "." + key] = line;
  }
  return out;
}

// The first key (in key order) given in both effective scenes with different values, else the
// first key only one of them holds, described.
std::string firstDifference(const std::string& storedToml, const std::string& currentToml) {
  const auto there = keyLines(storedToml), here = keyLines(currentToml);
  auto lineOf = [](const std::map<std::string, std::string>& m, const std::string& key) {
    const auto it = m.find(key);
    return it == m.end() ? std::string("not set") : "'" + it->second + "'";
  };
  for (const bool inBoth : {true, false})
    for (const auto* side : {&there, &here})
      for (const auto& entry : *side) {
        if (inBoth != (there.count(entry.first) && here.count(entry.first))) continue;
        const std::string a = lineOf(there, entry.first), b = lineOf(here, entry.first);
        if (a != b) return entry.first + " is " + a + " there, " + b + " here";
      }
  return "the effective scenes differ";
}

}  // namespace

void checkSameScene(hid_t root, const Scene& scene, const std::string& path) {
  const std::string stored = readSceneToml(root, path), current = scene.effectiveToml();
  if (stored == current) return;
  throw IoError(path + ": saved for another scene (" + firstDifference(stored, current) +
                "); restart with the scene it was saved for");
}

std::string checkpointPathOf(const StageEnv& env) {
  const auto& a = env.args();
  if (!a.count("checkpoint")) return "";
  const std::string path = a["checkpoint"].as<std::string>();
  checkOutputPath({"--checkpoint", path}, {{"--from", a.count("from") ? a["from"].as<std::string>() : ""}});
  return path;
}

void addSubscriberCheckpointOptions(cxxopts::Options& o) {
  o.add_options()("checkpoint", "save the whole state to FILE.h5 at every checkpoint message of the stream",
                  cxxopts::value<std::string>())(
      "restart", "continue from a state FILE.h5 saved by --checkpoint; the stream must continue where it was saved",
      cxxopts::value<std::string>())("restart-checkpoint",
                                     "restart from checkpoint N: FILE.h5 or the FILE.previous.h5 kept beside it",
                                     cxxopts::value<int>());
}

std::string checkpointLogLine(const StreamPosition& p, double time_s) {
  return "checkpoint " + std::to_string(p.checkpoints) + " at t = " + formatted("%.9g", time_s) + " s";
}

std::string timedCheckpoint(const StreamPosition& position, double time_s, const std::string& path,
                            const std::function<void()>& save) {
  const std::string line = checkpointLogLine(position, time_s);
  if (path.empty()) return line;
  const auto t0 = std::chrono::steady_clock::now();
  save();
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(path, ec);
  return line + ": " + path + ", " + formatted("%.0f", ec ? 0.0 : static_cast<double>(bytes) / 1e3) + " kB in " +
         formatted("%.1f", ms) + " ms";
}

}  // namespace fbmr
