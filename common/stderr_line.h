// One line to stderr in one write(2). The stages of a member share one stderr (a pipe or a log
// file); a write of up to PIPE_BUF bytes to a pipe, and an O_APPEND write to a file, is atomic, so
// two stages' lines never interleave within a line, as they did when a stream wrote the stage
// name and the message with separate writes.
#pragma once

#include <string>

namespace fbmr {

// Writes `line` and a newline to file descriptor 2 (retrying on EINTR and short writes).
void writeStderrLine(std::string line) noexcept;

}  // namespace fbmr
