#include "common/stage.h"

#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <iostream>
#include <new>

#include "common/errors.h"
#include "common/scene_schema.h"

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

Scene StageEnv::loadScene() const {
  const std::string path = required("scene");
  std::vector<std::string> overrides;
  if (args_.count("set")) overrides = args_["set"].as<std::vector<std::string>>();
  std::vector<std::string> presets;
  if (args_.count("preset")) presets = args_["preset"].as<std::vector<std::string>>();
  return Scene::load(path, overrides, presets);
}

std::string StageEnv::required(const std::string& flag) const {
  if (!args_.count(flag) || args_[flag].as<std::string>().empty())
    throw InputError("missing required option --" + flag + " (see " + name_ + " --help)");
  return args_[flag].as<std::string>();
}

void StageEnv::log(const std::string& line) const { std::cerr << name_ << ": " << line << std::endl; }

namespace {
// The stages of a pipeline often share one host (simulate, mrsim and average on 2 cores). With
// libgomp's default spin-waiting, OpenMP threads of one process then burn the cores the others
// need: measured here, a 6000-particle stream ran 12x slower. Passive waiting avoids that; libgomp
// reads the variable when it loads, before main, so the process re-executes itself once with it
// set. A user who sets OMP_WAIT_POLICY themselves is left alone.
void ensurePassiveOpenMpWaiting(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY")) return;
  setenv("OMP_WAIT_POLICY", "passive", 1);
  execv("/proc/self/exe", argv);  // returns only on failure: then carry on as we are
}
}  // namespace

int runStage(int argc, char** argv, const StageDefinition& stage) {
  ensurePassiveOpenMpWaiting(argv);
  std::signal(SIGINT, onStopSignal);
  std::signal(SIGTERM, onStopSignal);
  std::signal(SIGPIPE, SIG_IGN);
  std::signal(SIGXFSZ, SIG_IGN);  // beyond the file size limit a write fails (EFBIG) and is reported
  auto fail = [&](ExitCode code, const std::string& message) {
    std::cerr << stage.name << ": error: " << message << std::endl;
    return static_cast<int>(code);
  };
  try {
    cxxopts::Options options(stage.name, stage.description);
    options.add_options()("h,help", "show this help");
    if (stage.usesScene)
      options.add_options()("scene", "scene file (TOML)", cxxopts::value<std::string>())(
          "set", "override a scene key: table.key=value (repeatable)", cxxopts::value<std::vector<std::string>>())(
          "preset", "overlay a preset file of scene keys (TOML, e.g. scenes/presets/fast.toml) before --set "
          "(repeatable)", cxxopts::value<std::vector<std::string>>())(
          "list-keys", "print every scene key with its type, unit, default, range and meaning, and exit");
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
    if (stage.usesScene && args.count("list-keys")) {
      std::cout << "# Scene keys (" << stage.name << " --list-keys)\n" << sceneKeyReference();
      return 0;
    }
    if (!args.unmatched().empty())
      throw InputError("unexpected argument '" + args.unmatched().front() + "' (see " + stage.name + " --help)");
    StageEnv env(stage.name, args, Provenance::current(stage.name, argc, argv));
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
    return fail(ExitCode::resourceExhausted, "out of memory: the scene needs more memory than this process can have "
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
