// One error policy for the whole project (docs/style.md practice 10).
// Libraries throw these; only runStage (common/stage.h) prints them and chooses the exit code.
// Each message is one line that names the input (file, key, endpoint, message) and what is wrong.
#pragma once

#include <stdexcept>
#include <string>

namespace fbmr {

// Bad user input: a scene key, a command-line flag, a value out of range.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A file that cannot be read or written, or whose content is not what the reader needs.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A stream message that is malformed, out of sequence, of an unknown version, or missing.
class ProtocolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A simulation that has become unphysical (NaN, escaped particle, excessive overlap).
class InstabilityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A resource ran out: memory (std::bad_alloc, mapped to this by runStage), disk space or the file
// size limit while writing an output.
class ResourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Exit codes used by every executable (runStage maps the exception type to these).
enum class ExitCode : int {
  ok = 0,
  internalError = 1,
  inputError = 2,
  ioError = 3,
  protocolError = 4,
  instabilityError = 5,
  resourceExhausted = 6,
  interrupted = 130,
};

}  // namespace fbmr
