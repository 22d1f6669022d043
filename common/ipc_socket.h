// The Unix-domain socket behind a publisher's ipc:// endpoint (docs/stream.md, "Who can join").
// ZeroMQ's own ipc bind deletes whatever is at the path first, so a second publisher would take
// over a live stream and a typo would delete a file. This binds the socket itself: bind(2)
// refuses an existing path atomically, so a file or a live socket there is never replaced. The
// bound descriptor is handed to ZeroMQ (ZMQ_USE_FD).
#pragma once

#include <sys/types.h>

#include <string>

namespace fbmr {

class BoundIpcSocket {
 public:
  // Binds and listens on path with mode 0600 (only this user can connect), or throws IoError
  // naming the path: an existing file, or a socket that accepts connections (another publisher),
  // is refused; a stale socket (nobody listening: a publisher killed by SIGKILL) is removed first.
  // A path starting with '@' is Linux's abstract namespace (no file).
  explicit BoundIpcSocket(const std::string& path);
  ~BoundIpcSocket();
  BoundIpcSocket(const BoundIpcSocket&) = delete;
  BoundIpcSocket& operator=(const BoundIpcSocket&) = delete;

  int fd() const noexcept { return fd_; }
  // ZeroMQ now owns the descriptor (it closes it); the path is still removed by the destructor.
  void release() noexcept { fd_ = -1; }

 private:
  std::string path_;
  int fd_ = -1;
  dev_t device_ = 0;  // identity of the socket file, so that the destructor removes only ours
  ino_t inode_ = 0;
};

}  // namespace fbmr
