// Checks on an output path made before any expensive work: the output must not be the same file as
// an input (the commit's rename would replace it), and its directory must exist and be writable
// (else a settled bed or a whole acquisition is lost at the end). One line, IoError.
#pragma once

#include <string>
#include <vector>

namespace fbmr {

// An input file and how the user named it (an option or scene key), for messages.
struct NamedPath {
  std::string name;  // e.g. "--from", "particles.from_file"
  std::string path;
};

// IoError if `output` is the same file as an input (the same path, or a link to it) or if the
// directory it goes in does not exist or is not writable.
void checkOutputPath(const NamedPath& output, const std::vector<NamedPath>& inputs);

}  // namespace fbmr
