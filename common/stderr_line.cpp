#include "common/stderr_line.h"

#include <unistd.h>

#include <cerrno>

namespace fbmr {

void writeStderrLine(std::string line) noexcept {
  line += '\n';
  const char* p = line.data();
  std::size_t left = line.size();
  while (left > 0) {
    const ssize_t n = ::write(2, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // nowhere left to report to
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

}  // namespace fbmr
