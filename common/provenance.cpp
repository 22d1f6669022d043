#include "common/provenance.h"

#include <unistd.h>

#include <algorithm>
#include <ctime>

#include "common/checksum.h"
#include "common/h5.h"
#include "common/scene.h"
#include "common/version.h"

namespace fbmr {

Provenance Provenance::current(const std::string& program, int argc, const char* const* argv) {
  Provenance p;
  p.program = program;
  p.version = c_projectVersion;
  p.gitCommit = c_gitCommit;
  for (int i = 0; i < argc; ++i) {
    if (i > 0) p.commandLine += ' ';
    p.commandLine += argv[i];
  }
  std::time_t now = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  p.startTime = buf;
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  p.host = host;
  return p;
}

void Provenance::addInput(const std::string& role, const std::string& path) {
  const bool listed = std::any_of(inputs.begin(), inputs.end(),
                                  [&](const ProvenanceInput& in) { return in.role == role && in.path == path; });
  if (!listed) inputs.push_back({role, path, sha256OfFile(path)});
}

std::string Provenance::describeInputs() const {
  std::string lines;
  for (const auto& in : inputs) lines += (lines.empty() ? "" : "\n") + in.role + "\t" + in.path + "\t" + in.sha256;
  return lines;
}

std::string versionLine(const std::string& program) {
  return program + " " + c_projectVersion + " (git " + c_gitCommit + ")";
}

void writeSceneAndProvenance(hid_t root, const Scene& scene, const Provenance& provenance) {
  h5::Handle sceneGroup = h5::createGroup(root, "scene");
  h5::writeAttribute(sceneGroup.get(), "toml", scene.effectiveToml());
  h5::writeAttribute(sceneGroup.get(), "source", scene.source());
  h5::Handle prov = h5::createGroup(root, "provenance");
  h5::writeAttribute(prov.get(), "program", provenance.program);
  h5::writeAttribute(prov.get(), "version", provenance.version);
  h5::writeAttribute(prov.get(), "git_commit", provenance.gitCommit);
  h5::writeAttribute(prov.get(), "input_files", provenance.describeInputs());
  h5::writeAttribute(prov.get(), "command_line", provenance.commandLine);
  h5::writeAttribute(prov.get(), "start_time", provenance.startTime);
  h5::writeAttribute(prov.get(), "host", provenance.host);
}

std::string readSceneToml(hid_t root, const std::string& file) {
  h5::Handle g = h5::openGroup(root, "scene", file);
  return h5::readStringAttribute(g.get(), "toml", file + ": /scene");
}

}  // namespace fbmr
