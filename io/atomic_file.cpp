#include "io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace motionopt {

namespace fs = std::filesystem;

namespace {

fs::path folder_of(const fs::path& target) {
  const fs::path folder = target.parent_path();
  return folder.empty() ? fs::path(".") : folder;
}

std::string temp_prefix(const fs::path& target) {
  return "." + target.filename().string() + ".tmp-";
}

}  // namespace

AtomicFileWriter::AtomicFileWriter(const std::string& path) : path_(path) {
  const fs::path target(path);
  const fs::path folder = folder_of(target);
  std::string pattern = (folder / (temp_prefix(target) + "XXXXXX")).string();
  // mkstemp picks a fresh name atomically, so concurrent writers never share a temp file.
  int fd = ::mkstemp(pattern.data());
  if (fd < 0) {
    throw std::runtime_error(path + ": cannot create a temporary file in " + folder.string() +
                             ": " + std::strerror(errno));
  }
  ::close(fd);
  temp_path_ = pattern;
  out_.open(temp_path_, std::ios::binary | std::ios::trunc);
  if (!out_) {
    std::remove(temp_path_.c_str());
    throw std::runtime_error(path + ": cannot open temporary file " + temp_path_);
  }
}

AtomicFileWriter::~AtomicFileWriter() {
  if (!committed_) {
    out_.close();
    std::remove(temp_path_.c_str());
  }
}

void AtomicFileWriter::commit() {
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok || out_.fail()) throw std::runtime_error(path_ + ": write failed (" + temp_path_ + ")");
  int fd = ::open(temp_path_.c_str(), O_RDONLY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
  // mkstemp makes the file 0600: keep the target's mode, or the usual 0644 for a new file
  // (umask cannot be read without changing it, which races with other threads).
  struct stat target_stat;
  const mode_t mode = ::stat(path_.c_str(), &target_stat) == 0 ? (target_stat.st_mode & 07777) : 0644;
  ::chmod(temp_path_.c_str(), mode);
  if (std::rename(temp_path_.c_str(), path_.c_str()) != 0) {
    throw std::runtime_error(path_ + ": cannot rename " + temp_path_ + " into place: " +
                             std::strerror(errno));
  }
  committed_ = true;
}

void write_file_atomically(const std::string& path, const std::string& contents) {
  AtomicFileWriter writer(path);
  writer.stream().write(contents.data(), static_cast<std::streamsize>(contents.size()));
  writer.commit();
}

int remove_stale_temporaries(const std::string& path) {
  const fs::path target(path);
  const std::string prefix = temp_prefix(target);
  std::error_code ec;
  int removed = 0;
  for (fs::directory_iterator it(folder_of(target), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    // mkstemp's suffix is exactly six characters.
    if (name.size() == prefix.size() + 6 && name.compare(0, prefix.size(), prefix) == 0) {
      std::error_code remove_error;
      if (fs::remove(it->path(), remove_error)) ++removed;
    }
  }
  return removed;
}

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) {
    bool eq = fs::equivalent(a, b, ec);
    if (!ec) return eq;
  }
  return fs::weakly_canonical(fs::absolute(a), ec) == fs::weakly_canonical(fs::absolute(b), ec);
}

void refuse_overwriting_input(const std::string& output, const std::vector<std::string>& inputs,
                              bool force) {
  if (force) return;
  for (const std::string& input : inputs) {
    if (same_file(output, input)) {
      throw std::invalid_argument(output + ": output path is the same file as input " + input +
                                  "; refusing to overwrite it (force to allow)");
    }
  }
}

}  // namespace motionopt
