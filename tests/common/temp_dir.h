// A fresh, empty folder under the system's temp directory for one test, named after the test
// and this process (ctest runs tests of one binary in parallel processes).
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

namespace motionopt::testing {

inline std::string fresh_temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("motionopt_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace motionopt::testing
