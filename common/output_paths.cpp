#include "common/output_paths.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "common/errors.h"

namespace fbmr {

namespace {

namespace fs = std::filesystem;

// Same file: both exist and are one inode, or their absolute, normalised paths agree.
bool sameFile(const std::string& a, const std::string& b) {
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) return fs::equivalent(a, b, ec);
  return fs::weakly_canonical(a, ec) == fs::weakly_canonical(b, ec);
}

// Creates and removes the output's PATH.partial (common/h5.h), so that a file name the directory
// cannot hold (too long, read-only filesystem, a directory in the way) fails now, not after the
// work. An existing PATH.partial (a run killed while writing) is left alone, but must be writable.
void probePartialFile(const NamedPath& output) {
  const std::string partial = output.path + ".partial";
  const int fd = ::open(partial.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd >= 0) {
    ::close(fd);
    ::unlink(partial.c_str());
    return;
  }
  if (errno == EEXIST && access(partial.c_str(), W_OK) == 0 && !fs::is_directory(partial)) return;
  throw IoError(output.name + " " + output.path + ": cannot create " + partial + ": " + std::strerror(errno));
}

}  // namespace

void checkOutputPath(const NamedPath& output, const std::vector<NamedPath>& inputs) {
  for (const NamedPath& in : inputs)
    if (!in.path.empty() && sameFile(output.path, in.path))
      throw IoError(output.name + " " + output.path + ": is the same file as the input " + in.name + " " + in.path +
                    "; writing it would replace the input (choose another output)");
  fs::path dir = fs::path(output.path).parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw IoError(output.name + " " + output.path + ": directory " + dir.string() + " does not exist");
  if (access(dir.c_str(), W_OK) != 0)
    throw IoError(output.name + " " + output.path + ": cannot write in " + dir.string() + ": " + std::strerror(errno));
  if (fs::is_directory(output.path, ec))
    throw IoError(output.name + " " + output.path + ": is a directory; the output needs a file name");
  probePartialFile(output);
}

}  // namespace fbmr
