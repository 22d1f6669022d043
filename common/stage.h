// The skeleton every executable shares (docs/style.md practice 6): runStage parses the command line
// (with --scene and --set), installs the stop handler, runs the stage, and turns every error
// into one line on stderr and its exit code (common/errors.h). main.cpp files are a few lines.
#pragma once

#include <cxxopts.hpp>

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/provenance.h"
#include "common/scene.h"

namespace fbmr {

// What a running stage gets from the skeleton.
class StageEnv {
 public:
  StageEnv(std::string name, const cxxopts::ParseResult& args, Provenance provenance)
      : name_(std::move(name)), args_(args), provenance_(std::move(provenance)) {}
  const std::string& name() const noexcept { return name_; }
  const cxxopts::ParseResult& args() const noexcept { return args_; }
  const Provenance& provenance() const noexcept { return provenance_; }
  // The scene named by --scene, with every --preset and --set applied (InputError if --scene is
  // missing); the scene and preset files join the provenance's inputs.
  Scene loadScene();
  // Adds a file the run reads to the provenance of its outputs, with its checksum.
  void addInput(const std::string& role, const std::string& path) { provenance_.addInput(role, path); }
  // A required string option (InputError naming the flag if absent).
  std::string required(const std::string& flag) const;
  // One line on stderr prefixed by the stage name.
  void log(const std::string& line) const;
  // Called once a run has read its whole setup from the scene, before its main loop: one warning
  // line per key of `tables` that the scene sets and the run has not read, except `exempt` (keys
  // the same scene legitimately sets for another mode of the stage). The exit status is unaffected.
  void warnUnreadSceneKeys(const Scene& scene, const std::vector<std::string>& tables,
                           const std::vector<std::string>& exempt = {}) const;

 private:
  std::string name_;
  const cxxopts::ParseResult& args_;
  Provenance provenance_;
};

struct StageDefinition {
  std::string name;         // executable name
  std::string description;  // one line for --help
  bool usesScene = true;    // adds --scene and --set
  std::function<void(cxxopts::Options&)> addOptions;
  std::function<void(StageEnv&)> run;  // throws on failure
  bool usesThreads = false;            // adds --threads N (0, the default: all cores or OMP_NUM_THREADS)
  // Options whose values name input files (a value that is no regular file, such as a stream
  // endpoint, is skipped): each file's name and checksum go into the provenance of the outputs.
  std::vector<std::string> inputFileOptions;
};

int runStage(int argc, char** argv, const StageDefinition& stage);

// True once SIGINT or SIGTERM has arrived; long loops check it and stop without committing.
bool stopRequested() noexcept;
// Throws InputError("interrupted") style error if a stop was requested (for loop checks).
void throwIfStopRequested(const std::string& stage);

}  // namespace fbmr
