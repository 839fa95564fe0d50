// An exclusive lock on a lock file (flock), held for the object's lifetime. The kernel drops
// it when the holder dies, so a process killed with -9 never leaves the others waiting; the
// lock file itself stays (removing it would let two holders lock different files).
#pragma once

#include <optional>
#include <string>

namespace motionopt {

class FileLock {
 public:
  // Blocks until the lock is held. Creates the file (not its folder) when missing. Throws
  // std::runtime_error naming the file when it cannot be opened or locked.
  explicit FileLock(const std::string& path);
  // The lock when it is free now, else nothing.
  static std::optional<FileLock> try_lock(const std::string& path);
  ~FileLock();
  FileLock(FileLock&& other) noexcept;
  FileLock& operator=(FileLock&&) = delete;
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  FileLock(const std::string& path, bool wait, bool* acquired);
  int fd_ = -1;
};

}  // namespace motionopt
