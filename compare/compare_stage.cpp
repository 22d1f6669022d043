#include "compare/compare_stage.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/errors.h"
#include "common/format.h"
#include "common/h5.h"
#include "common/map_file.h"
#include "common/message_io.h"
#include "common/output_paths.h"
#include "common/scene.h"
#include "compare/map_difference.h"

#ifndef FBMR_FIGURES_SCRIPT
#error "FBMR_FIGURES_SCRIPT must name compare/figures.py"
#endif
#ifndef FBMR_PYTHON
#define FBMR_PYTHON "/usr/bin/python3"
#endif

namespace fbmr {

namespace {

struct MapRef {
  std::string file;
  std::string method;  // empty: every map in the file
};

MapRef parseMapRef(const std::string& text) {
  // FILE.h5[:METHOD]; the method part never holds a '/', which keeps paths with ':' intact.
  const auto colon = text.rfind(':');
  if (colon != std::string::npos && text.find('/', colon) == std::string::npos && isHdf5Path(text.substr(0, colon)))
    return {text.substr(0, colon), text.substr(colon + 1)};
  if (!isHdf5Path(text)) throw InputError("'" + text + "': expected FILE.h5 or FILE.h5:METHOD");
  return {text, ""};
}

std::vector<VelocityMap> loadMaps(const MapRef& ref) {
  std::vector<VelocityMap> maps;
  if (!ref.method.empty()) {
    maps.push_back(readMap(ref.file, ref.method));
    return maps;
  }
  for (const auto& name : listMaps(ref.file)) maps.push_back(readMap(ref.file, name));
  if (maps.empty()) throw IoError(ref.file + ": holds no maps");
  return maps;
}

// The bed radius from the reference file's scene (bed.diameter_m), unless given on the command line.
double bedRadiusOf(const std::string& file) {
  h5::Handle f = h5::openForReading(file);
  const Scene scene = Scene::fromString(readSceneToml(f.get(), file), file + ":/scene");
  return 0.5 * scene.getDouble("bed.diameter_m");
}

void addOptions(cxxopts::Options& o) {
  o.add_options()("reference", "reference map FILE.h5[:METHOD] (e.g. mr.h5:mr_type)", cxxopts::value<std::string>())(
      "maps", "maps to compare: FILE.h5[:METHOD] ... (positional)", cxxopts::value<std::vector<std::string>>())(
      "zmax-m", "compare pixels with centre z <= zmax (paper: 40 mm)", cxxopts::value<double>()->default_value("0.04"))(
      "bed-radius-m", "compare pixels with centre |x| < radius (default: the reference scene's bed)",
      cxxopts::value<double>())("csv", "write the table as CSV to FILE", cxxopts::value<std::string>())(
      "figures", "write PNG figures into DIR: maps, differences, profiles and the table as bars",
      cxxopts::value<std::string>());
  o.parse_positional({"maps"});
  o.positional_help("FILE.h5[:METHOD] ...");
}

// figures.py's exit status (-1: killed by a signal) and its error line without the
// "figures.py: error: " prefix; its other stderr lines are passed on, so compare prints one
// error line of its own.
struct FiguresRun {
  int exitCode = 0;
  std::string errorLine;
};

FiguresRun runFiguresScript(std::vector<char*>& argv) {
  int err[2];
  if (pipe2(err, O_CLOEXEC) != 0) throw IoError(std::string("--figures: cannot make a pipe: ") + std::strerror(errno));
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid < 0) {
    ::close(err[0]);
    ::close(err[1]);
    throw IoError(std::string("--figures: cannot start " FBMR_FIGURES_SCRIPT ": ") + std::strerror(errno));
  }
  if (pid == 0) {
    dup2(err[1], STDERR_FILENO);
    execv(argv[0], argv.data());
    std::fprintf(stderr, "figures.py: error: cannot run %s: %s\n", argv[0], std::strerror(errno));
    _exit(127);
  }
  ::close(err[1]);
  std::string text;
  char buf[4096];
  for (ssize_t n; (n = ::read(err[0], buf, sizeof buf)) != 0;) {
    if (n > 0)
      text.append(buf, static_cast<std::size_t>(n));
    else if (errno != EINTR)
      break;
  }
  ::close(err[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
  FiguresRun run{WIFEXITED(status) ? WEXITSTATUS(status) : -1, ""};
  const std::string prefix = "figures.py: error: ";
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (run.exitCode != 0 && line.starts_with(prefix))
      run.errorLine = line.substr(prefix.size());
    else
      std::fprintf(stderr, "%s\n", line.c_str());
  }
  return run;
}

// The figures of figures.py, with the table's values (one per map, m^2/s^2) for its Table 5 chart.
void writeFigures(const std::string& dir, const std::string& reference, const std::vector<std::string>& maps,
                  const std::vector<double>& squaredDifference_m2_s2, std::size_t pixels, double zMax,
                  double bedRadius) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError("--figures " + dir + ": cannot create the directory: " + ec.message());
  // Values joined to their options and `--` before the maps: a file named like an option
  // ("--out=X.h5") stays a file name.
  std::vector<std::string> args = {FBMR_PYTHON,
                                   FBMR_FIGURES_SCRIPT,
                                   "--out=" + dir,
                                   "--zmax-m=" + std::to_string(zMax),
                                   "--bed-radius-m=" + std::to_string(bedRadius),
                                   "--reference=" + reference};
  std::string table;
  for (double d : squaredDifference_m2_s2) table += (table.empty() ? "" : ",") + formatted("%.17g", d);
  args.push_back("--squared-difference-m2-s2=" + table);
  args.push_back("--pixels=" + std::to_string(pixels));
  args.push_back("--");
  for (const auto& m : maps) args.push_back(m);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const FiguresRun run = runFiguresScript(argv);
  if (run.exitCode == 0) return;
  const std::string what =
      "--figures " + dir + ": " +
      (run.errorLine.empty() ? std::string(FBMR_FIGURES_SCRIPT " failed (exit " + std::to_string(run.exitCode) + ")")
                             : run.errorLine);
  if (run.exitCode == static_cast<int>(ExitCode::resourceExhausted)) throw ResourceError(what);
  throw IoError(what);
}

struct Row {
  std::string method, file;
  std::vector<double> velocity_m_s;  // as compared (comparedVelocity)
  SquaredDifference d;
};

// Every map named after --reference, checked against the reference's grid.
std::vector<Row> loadRows(const std::vector<std::string>& texts, const VelocityMap& ref, const std::string& refFile) {
  std::vector<Row> rows;
  for (const auto& text : texts) {
    const MapRef spec = parseMapRef(text);
    for (const auto& map : loadMaps(spec)) {
      if (!(map.grid == ref.grid))
        throw InputError(spec.file + ":" + map.method + " is on a " + map.grid.describe() + " grid, the reference " +
                         refFile + " on " + ref.grid.describe());
      rows.push_back({map.method, spec.file, comparedVelocity(map), {}});
    }
  }
  return rows;
}

// Names the maps defined at no pixel of the region, so that the user sees which one empties the set.
std::string undefinedMaps(const std::vector<Row>& rows, const std::vector<double>& ref_m_s,
                          const std::vector<bool>& region) {
  auto definedNowhere = [&](const std::vector<double>& v) {
    for (std::size_t i = 0; i < v.size(); ++i)
      if (region[i] && std::isfinite(v[i])) return false;
    return true;
  };
  std::string names;
  if (definedNowhere(ref_m_s)) names += " the reference";
  for (const auto& r : rows)
    if (definedNowhere(r.velocity_m_s)) names += " " + r.file + ":" + r.method;
  return names.empty() ? " (each is defined somewhere there, but not all at one pixel)"
                       : ";" + names + " defined nowhere there";
}

// Written as PATH.partial and renamed when every write and the close succeeded (a full disk or
// the file size limit shows only at the flush); a failed CSV leaves no file behind.
void writeCsv(const std::string& path, const std::vector<Row>& rows, const std::string& reference, double zMax,
              double bedRadius) {
  const std::string partial = path + ".partial";
  std::ofstream csv(partial);
  if (!csv) throw IoError("--csv " + path + ": cannot create " + partial + ": " + std::strerror(errno));
  csv.precision(17);
  csv << "method,file,squared_difference_m2_s2,pixels,reference,zmax_m,bed_radius_m\n";
  for (const auto& r : rows)
    csv << r.method << "," << r.file << "," << r.d.meanSquare_m2_s2 << "," << r.d.pixels << "," << reference << ","
        << zMax << "," << bedRadius << "\n";
  errno = 0;
  csv.close();
  if (!csv) {
    const int error = errno;
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
    const std::string what = "--csv " + path + ": writing the CSV failed" +
                             (error ? ": " + std::string(std::strerror(error)) : std::string());
    if (error == ENOSPC || error == EFBIG) throw ResourceError(what);
    throw IoError(what);
  }
  std::error_code ec;
  std::filesystem::rename(partial, path, ec);
  if (ec) throw IoError("--csv " + path + ": cannot rename " + partial + ": " + ec.message());
}

void run(StageEnv& env) {
  const auto& a = env.args();
  const MapRef refSpec = parseMapRef(env.required("reference"));
  if (!a.count("maps")) throw InputError("no maps to compare: give FILE.h5[:METHOD] ... after --reference");
  const auto refMaps = loadMaps(refSpec);
  if (refMaps.size() != 1)
    throw InputError("--reference " + refSpec.file + " holds " + std::to_string(refMaps.size()) +
                     " maps: name one as FILE.h5:METHOD");
  const VelocityMap& ref = refMaps.front();
  const std::vector<double> ref_m_s = comparedVelocity(ref);
  const double zMax = a["zmax-m"].as<double>();
  const double bedRadius = a.count("bed-radius-m") ? a["bed-radius-m"].as<double>() : bedRadiusOf(refSpec.file);
  const auto region = comparisonRegion(ref.grid, bedRadius, zMax);

  std::vector<NamedPath> inputs{{"--reference", refSpec.file}};
  for (const auto& text : a["maps"].as<std::vector<std::string>>()) inputs.push_back({"map", parseMapRef(text).file});
  if (a.count("csv")) checkOutputPath({"--csv", a["csv"].as<std::string>()}, inputs);

  std::vector<Row> rows = loadRows(a["maps"].as<std::vector<std::string>>(), ref, refSpec.file);
  std::vector<std::vector<double>> all{ref_m_s};
  for (const auto& r : rows) all.push_back(r.velocity_m_s);
  const auto pixels = commonPixels(region, all);
  for (auto& r : rows) r.d = squaredDifference(r.velocity_m_s, ref_m_s, pixels);
  const std::size_t n = rows.front().d.pixels;
  if (n == 0)
    throw InputError("no pixel inside the bed below z = " + std::to_string(zMax) +
                     " m is defined in every compared map and the reference" + undefinedMaps(rows, ref_m_s, region));

  const std::string reference = refSpec.file + ":" + ref.method;
  std::printf("Squared velocity difference from %s (paper eq 11-12), pixels with |x| < %.4g mm, z <= %.4g mm\n",
              reference.c_str(), bedRadius * 1e3, zMax * 1e3);
  std::printf(
      "N = %zu pixels for every row (where all maps and the reference are defined; frame2: never occupied "
      "= 0, eq 1)\n",
      n);
  std::printf("%-28s %22s  %s\n", "averaging procedure", "dv^2 (1e-3 m^2/s^2)", "file");
  for (const auto& r : rows)
    std::printf("%-28s %22.4g  %s\n", r.method.c_str(), r.d.meanSquare_m2_s2 * 1e3, r.file.c_str());

  if (a.count("csv")) writeCsv(a["csv"].as<std::string>(), rows, reference, zMax, bedRadius);
  if (a.count("figures")) {
    std::vector<std::string> figureArgs;
    std::vector<double> squaredDifference_m2_s2;
    for (const auto& r : rows) {
      figureArgs.push_back(r.file + ":" + r.method);
      squaredDifference_m2_s2.push_back(r.d.meanSquare_m2_s2);
    }
    writeFigures(a["figures"].as<std::string>(), reference, figureArgs, squaredDifference_m2_s2, n, zMax, bedRadius);
  }
}

}  // namespace

StageDefinition compareStage() {
  StageDefinition d;
  d.name = "compare";
  d.description =
      "squared-difference table (paper Table 5), CSV and figures of velocity maps. Every row uses one pixel set "
      "(eq 11-12's N): the pixels where all compared maps and the reference are defined; a frame2 voxel that no "
      "frame occupied counts as 0 velocity, as eq 1 counts each frame whose voxel is empty";
  d.usesScene = false;
  d.addOptions = addOptions;
  d.run = run;
  return d;
}

}  // namespace fbmr
