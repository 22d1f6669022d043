#include "common/ipc_socket.h"

#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstring>

#include "common/errors.h"

namespace fbmr {

namespace {

sockaddr_un unixAddress(const std::string& path, socklen_t& length) {
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof a.sun_path)
    throw InputError("--publish ipc://" + path + ": an ipc path must have 1 to " +
                     std::to_string(sizeof a.sun_path - 1) + " characters");
  std::memcpy(a.sun_path, path.data(), path.size());
  if (path[0] == '@') a.sun_path[0] = '\0';  // abstract namespace
  length = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + path.size() + (path[0] == '@' ? 0 : 1));
  return a;
}

std::string errnoText(int err) { return std::strerror(err); }

// True if something accepts connections on the socket at path (a live publisher).
bool socketIsLive(const sockaddr_un& address, socklen_t length) {
  const int probe = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (probe < 0) return true;  // cannot tell: treat as live, never delete
  const int rc = ::connect(probe, reinterpret_cast<const sockaddr*>(&address), length);
  const int err = errno;
  ::close(probe);
  return rc == 0 || err != ECONNREFUSED;
}

}  // namespace

BoundIpcSocket::BoundIpcSocket(const std::string& path) : path_(path) {
  socklen_t length = 0;
  const sockaddr_un address = unixAddress(path, length);
  const std::string what = "--publish ipc://" + path;
  for (int attempt = 0;; ++attempt) {
    fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) throw IoError(what + ": cannot create a socket: " + errnoText(errno));
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&address), length) == 0) break;
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    if (err != EADDRINUSE) throw IoError(what + ": cannot bind: " + errnoText(err));
    struct stat st {};
    const bool abstract = path[0] == '@';
    if (!abstract && ::lstat(path.c_str(), &st) == 0 && !S_ISSOCK(st.st_mode))
      throw IoError(what + ": " + path + " exists and is not a socket; refusing to replace it");
    if (attempt > 0 || socketIsLive(address, length))
      throw IoError(what + ": another publisher is live on " + path + "; refusing to take over its stream");
    if (abstract || ::unlink(path.c_str()) != 0)
      throw IoError(what + ": cannot remove the stale socket " + path + ": " + errnoText(errno));
  }
  if (path[0] != '@') {
    struct stat st {};
    if (::chmod(path.c_str(), S_IRUSR | S_IWUSR) != 0 || ::stat(path.c_str(), &st) != 0) {
      const int err = errno;
      ::close(fd_);
      ::unlink(path.c_str());
      throw IoError(what + ": cannot restrict the socket to this user: " + errnoText(err));
    }
    device_ = st.st_dev;
    inode_ = st.st_ino;
  }
  if (::listen(fd_, SOMAXCONN) != 0) {
    const int err = errno;
    ::close(fd_);
    if (path[0] != '@') ::unlink(path.c_str());
    throw IoError(what + ": cannot listen: " + errnoText(err));
  }
}

BoundIpcSocket::~BoundIpcSocket() {
  if (fd_ >= 0) ::close(fd_);
  if (path_[0] == '@') return;
  struct stat st {};
  if (::lstat(path_.c_str(), &st) == 0 && st.st_dev == device_ && st.st_ino == inode_) ::unlink(path_.c_str());
}

}  // namespace fbmr
