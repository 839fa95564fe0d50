#include "experiments/app/usage_error.h"

#include <filesystem>
#include <fstream>

namespace motionopt {

void require_readable_file(const std::string& path, const std::string& what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (path.empty()) throw UsageError(what + ": no file given");
  if (!fs::exists(path, ec)) throw UsageError(what + ": no such file: " + path);
  if (fs::is_directory(path, ec)) throw UsageError(what + ": is a directory, not a file: " + path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError(what + ": cannot read: " + path);
}

}  // namespace motionopt
