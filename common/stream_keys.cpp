#include "common/stream_keys.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "common/errors.h"

namespace fbmr {

namespace {

constexpr std::size_t c_z85KeyChars = 40;  // 32 bytes in Z85 (5 characters per 4 bytes)

bool isZ85(const std::string& s) {
  static const std::string alphabet =
      "0123456789abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ.-:+=^!/*?&<>()[]{}@%$#";
  return s.size() == c_z85KeyChars && s.find_first_not_of(alphabet) == std::string::npos;
}

std::string readKey(const std::string& dir, const std::string& name, bool secret) {
  const std::string path = dir + "/" + name;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw InputError("--keys " + dir + ": cannot read " + path + ": " + std::strerror(errno) +
                     " (make a key directory with `simulate --make-keys DIR`)");
  if (secret && (st.st_mode & (S_IRWXG | S_IRWXO)) != 0)
    throw InputError("--keys " + dir + ": " + path + " is readable by other users; chmod 600 it");
  std::ifstream in(path);
  std::string key;
  std::getline(in, key);
  if (!isZ85(key))
    throw InputError("--keys " + dir + ": " + path + " does not hold a key (one line of 40 Z85 characters)");
  return key;
}

void writeKey(const std::string& path, const std::string& key, mode_t mode) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode);
  if (fd < 0) throw IoError("--make-keys: cannot create " + path + ": " + std::strerror(errno));
  const std::string line = key + "\n";
  const bool written = ::write(fd, line.data(), line.size()) == static_cast<ssize_t>(line.size());
  const int err = errno;
  if (::close(fd) != 0 || !written) {
    ::unlink(path.c_str());
    throw IoError("--make-keys: cannot write " + path + ": " + std::strerror(written ? errno : err));
  }
}

}  // namespace

StreamKeys readPublisherKeys(const std::string& dir) {
  StreamKeys k;
  k.publisher = {readKey(dir, "publisher.public", false), readKey(dir, "publisher.secret", true)};
  k.subscriber.public_z85 = readKey(dir, "subscriber.public", false);
  return k;
}

StreamKeys readSubscriberKeys(const std::string& dir) {
  StreamKeys k;
  k.publisher.public_z85 = readKey(dir, "publisher.public", false);
  k.subscriber = {readKey(dir, "subscriber.public", false), readKey(dir, "subscriber.secret", true)};
  return k;
}

void writeStreamKeys(const std::string& dir, const StreamKeys& k) {
  if (::mkdir(dir.c_str(), S_IRWXU) != 0 && errno != EEXIST)
    throw IoError("--make-keys " + dir + ": cannot create the directory: " + std::strerror(errno));
  for (const char* name : {"publisher.public", "publisher.secret", "subscriber.public", "subscriber.secret"})
    if (::access((dir + "/" + name).c_str(), F_OK) == 0)
      throw IoError("--make-keys " + dir + ": " + dir + "/" + name + " exists; keys are never replaced");
  writeKey(dir + "/publisher.public", k.publisher.public_z85, 0644);
  writeKey(dir + "/publisher.secret", k.publisher.secret_z85, 0600);
  writeKey(dir + "/subscriber.public", k.subscriber.public_z85, 0644);
  writeKey(dir + "/subscriber.secret", k.subscriber.secret_z85, 0600);
}

}  // namespace fbmr
