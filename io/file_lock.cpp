#include "io/file_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace motionopt {

FileLock::FileLock(const std::string& path, bool wait, bool* acquired) {
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(path + ": cannot open lock file: " + std::strerror(errno));
  int rc;
  do {
    rc = ::flock(fd_, LOCK_EX | (wait ? 0 : LOCK_NB));
  } while (rc != 0 && errno == EINTR);
  if (rc == 0) {
    if (acquired) *acquired = true;
    return;
  }
  const int error = errno;
  ::close(fd_);
  fd_ = -1;
  if (!wait && error == EWOULDBLOCK) {
    if (acquired) *acquired = false;
    return;
  }
  throw std::runtime_error(path + ": cannot lock: " + std::strerror(error));
}

FileLock::FileLock(const std::string& path) : FileLock(path, true, nullptr) {}

std::optional<FileLock> FileLock::try_lock(const std::string& path) {
  bool acquired = false;
  FileLock lock(path, false, &acquired);
  if (!acquired) return std::nullopt;
  return lock;
}

FileLock::FileLock(FileLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }

FileLock::~FileLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the only descriptor releases the flock
}

}  // namespace motionopt
