// What produced a file: stored in /provenance of every output (docs/formats.md).
#pragma once

#include <hdf5.h>

#include <string>

namespace fbmr {

class Scene;

struct Provenance {
  std::string program;      // simulate, mrsim, average, compare
  std::string version;      // project version
  std::string commandLine;  // argv joined
  std::string startTime;    // ISO 8601, UTC
  std::string host;

  static Provenance current(const std::string& program, int argc, const char* const* argv);
};

// Writes /scene (attribute `toml`: the effective scene) and /provenance (attributes) into a file.
void writeSceneAndProvenance(hid_t root, const Scene& scene, const Provenance& provenance);
// The effective scene text stored in a file (IoError if absent).
std::string readSceneToml(hid_t root, const std::string& file);

}  // namespace fbmr
