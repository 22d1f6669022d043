#include "common/stage.h"

#include <omp.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <new>

#include "common/errors.h"
#include "common/scene_schema.h"
#include "common/stderr_line.h"

namespace fbmr {

namespace {
volatile std::sig_atomic_t g_stop = 0;
extern "C" void onStopSignal(int) { g_stop = 1; }

class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
}  // namespace

bool stopRequested() noexcept { return g_stop != 0; }

void throwIfStopRequested(const std::string& stage) {
  if (stopRequested()) throw Interrupted(stage + ": stopped by signal; no complete output was written");
}

Scene StageEnv::loadScene() {
  const std::string path = required("scene");
  std::vector<std::string> overrides;
  if (args_.count("set")) overrides = args_["set"].as<std::vector<std::string>>();
  std::vector<std::string> presets;
  if (args_.count("preset")) presets = args_["preset"].as<std::vector<std::string>>();
  Scene scene = Scene::load(path, overrides, presets);
  addInput("--scene", path);
  for (const auto& preset : presets) addInput("--preset", preset);
  return scene;
}

std::string StageEnv::required(const std::string& flag) const {
  if (!args_.count(flag) || args_[flag].as<std::string>().empty())
    throw InputError("missing required option --" + flag + " (see " + name_ + " --help)");
  return args_[flag].as<std::string>();
}

void StageEnv::log(const std::string& line) const { writeStderrLine(name_ + ": " + line); }

void StageEnv::warnUnreadSceneKeys(const Scene& scene, const std::vector<std::string>& tables,
                                   const std::vector<std::string>& exempt) const {
  for (const auto& unread : scene.unreadKeys(tables, exempt))
    log("warning: " + unread + " is set but not used by this run");
}

namespace {
// The stages of a pipeline often share one host (simulate, mrsim and average on 2 cores). With
// libgomp's default spin-waiting, OpenMP threads of one process then spin on the cores the others
// need, and the whole stream runs at the pace of the starved stage. Passive waiting avoids that; libgomp
// reads the variable when it loads, before main, so the process re-executes itself once with it
// set. A user who sets OMP_WAIT_POLICY themselves is left alone.
void ensurePassiveOpenMpWaiting(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY")) return;
  setenv("OMP_WAIT_POLICY", "passive", 1);
  execv("/proc/self/exe", argv);  // returns only on failure: then carry on as we are
}
}  // namespace

namespace {

struct OptionKind {
  bool list = false;  // takes several values (repeatable)
  bool flag = false;  // takes none
};

// Every option by its long name (the short one where it has none).
std::map<std::string, OptionKind> optionKinds(const cxxopts::Options& options) {
  std::map<std::string, OptionKind> kinds;
  for (const auto& group : options.groups())
    for (const auto& o : options.group_help(group).options)
      kinds[o.l.empty() ? o.s : o.l.front()] = {o.is_container, o.is_boolean};
  return kinds;
}

// An option of one value given twice would silently keep one of them.
void refuseRepeatedOptions(const cxxopts::ParseResult& args, const std::map<std::string, OptionKind>& kinds,
                           const std::string& stage) {
  for (const auto& [name, kind] : kinds)
    if (!kind.list && !kind.flag && args.count(name) > 1)
      throw InputError("--" + name + " is given " + std::to_string(args.count(name)) +
                       " times but takes one value (see " + stage + " --help)");
}

// --threads N: N OpenMP threads; 0 leaves OpenMP's default (all cores, or OMP_NUM_THREADS).
void applyThreadsOption(const cxxopts::ParseResult& args) {
  const int threads = args["threads"].as<int>();
  if (threads < 0) throw InputError("--threads " + std::to_string(threads) + ": must be 0 (all cores) or more");
  if (threads > 0) omp_set_num_threads(threads);
}

void addInputFiles(Provenance& provenance, const cxxopts::ParseResult& args,
                   const std::map<std::string, OptionKind>& kinds, const std::vector<std::string>& names) {
  for (const auto& name : names) {
    if (!args.count(name)) continue;
    const std::vector<std::string> values = kinds.at(name).list
                                                ? args[name].as<std::vector<std::string>>()
                                                : std::vector<std::string>{args[name].as<std::string>()};
    for (const auto& path : values) {
      std::error_code ec;
      if (std::filesystem::is_regular_file(path, ec)) provenance.addInput("--" + name, path);
    }
  }
}

}  // namespace

int runStage(int argc, char** argv, const StageDefinition& stage) {
  ensurePassiveOpenMpWaiting(argv);
  std::signal(SIGINT, onStopSignal);
  std::signal(SIGTERM, onStopSignal);
  std::signal(SIGPIPE, SIG_IGN);
  std::signal(SIGXFSZ, SIG_IGN);  // beyond the file size limit a write fails (EFBIG) and is reported
  auto fail = [&](ExitCode code, const std::string& message) {
    writeStderrLine(stage.name + ": error: " + message);
    return static_cast<int>(code);
  };
  try {
    cxxopts::Options options(stage.name, stage.description);
    options.add_options()("h,help", "show this help")("version", "print the version and the git commit, and exit");
    if (stage.usesScene)
      options.add_options()("scene", "scene file (TOML)", cxxopts::value<std::string>())(
          "set", "override a scene key: table.key=value (repeatable)", cxxopts::value<std::vector<std::string>>())(
          "preset",
          "overlay a preset file of scene keys (TOML, e.g. scenes/presets/fast.toml) before --set "
          "(repeatable)",
          cxxopts::value<std::vector<std::string>>())(
          "list-keys", "print every scene key with its type, unit, default, range and meaning, and exit");
    if (stage.usesThreads)
      options.add_options()("threads", "OpenMP threads; 0: all cores (or OMP_NUM_THREADS)",
                            cxxopts::value<int>()->default_value("0"));
    stage.addOptions(options);
    cxxopts::ParseResult args = [&] {
      try {
        return options.parse(argc, argv);
      } catch (const cxxopts::exceptions::exception& e) {
        throw InputError(std::string(e.what()) + " (see " + stage.name + " --help)");
      }
    }();
    if (args.count("help")) {
      std::cout << options.help() << std::endl;
      return 0;
    }
    if (args.count("version")) {
      std::cout << versionLine(stage.name) << std::endl;
      return 0;
    }
    if (stage.usesScene && args.count("list-keys")) {
      std::cout << "# Scene keys (" << stage.name << " --list-keys)\n" << sceneKeyReference();
      return 0;
    }
    if (!args.unmatched().empty())
      throw InputError("unexpected argument '" + args.unmatched().front() + "' (see " + stage.name + " --help)");
    const std::map<std::string, OptionKind> kinds = optionKinds(options);
    refuseRepeatedOptions(args, kinds, stage.name);
    if (stage.usesThreads) applyThreadsOption(args);
    Provenance provenance = Provenance::current(stage.name, argc, argv);
    addInputFiles(provenance, args, kinds, stage.inputFileOptions);
    StageEnv env(stage.name, args, std::move(provenance));
    stage.run(env);
    return static_cast<int>(ExitCode::ok);
  } catch (const InputError& e) {
    return fail(ExitCode::inputError, e.what());
  } catch (const IoError& e) {
    return fail(ExitCode::ioError, e.what());
  } catch (const ProtocolError& e) {
    return fail(ExitCode::protocolError, e.what());
  } catch (const InstabilityError& e) {
    return fail(ExitCode::instabilityError, e.what());
  } catch (const ResourceError& e) {
    return fail(ExitCode::resourceExhausted, e.what());
  } catch (const std::bad_alloc&) {
    return fail(ExitCode::resourceExhausted,
                "out of memory: the scene needs more memory than this process can have "
                "(particles.count, map or grid sizes?)");
  } catch (const Interrupted& e) {
    return fail(ExitCode::interrupted, e.what());
  } catch (const cxxopts::exceptions::exception& e) {
    return fail(ExitCode::inputError, e.what());
  } catch (const std::exception& e) {
    return fail(ExitCode::internalError, std::string("internal error: ") + e.what());
  }
}

}  // namespace fbmr
