// What produced a file: stored in /provenance of every output (docs/formats.md).
#pragma once

#include <hdf5.h>

#include <string>
#include <vector>

namespace fbmr {

class Scene;

// An input file of a run, by the option or scene key that named it, with its SHA-256.
struct ProvenanceInput {
  std::string role;  // "--scene", "--preset", "--from", "particles.from_file", ...
  std::string path;  // as given
  std::string sha256;
};

struct Provenance {
  std::string program;      // simulate, mrsim, average, compare
  std::string version;      // project version
  std::string commandLine;  // argv joined
  std::string startTime;    // ISO 8601, UTC
  std::string host;
  std::string gitCommit;  // commit of the build ("unknown" outside a git checkout)
  std::vector<ProvenanceInput> inputs;

  static Provenance current(const std::string& program, int argc, const char* const* argv);
  // Adds a file the run reads, with its checksum (IoError if it cannot be read); a path already
  // listed under the same role is not added twice.
  void addInput(const std::string& role, const std::string& path);
  // The inputs one per line, "ROLE<TAB>PATH<TAB>SHA256": the attribute `input_files`.
  std::string describeInputs() const;
};

// "simulate 0.1.0 (git 87bcd36ec192)": what --version prints.
std::string versionLine(const std::string& program);

// Writes /scene (attribute `toml`: the effective scene) and /provenance (attributes) into a file.
void writeSceneAndProvenance(hid_t root, const Scene& scene, const Provenance& provenance);
// The effective scene text stored in a file (IoError if absent).
std::string readSceneToml(hid_t root, const std::string& file);

}  // namespace fbmr
