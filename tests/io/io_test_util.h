// Helpers shared by the io tests: scratch folders and Debian's Python with numpy.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "kinematics/mjcf_loader.h"
#include "kinematics/model.h"

namespace motionopt::test {

inline std::string shared_dir() { return MOTIONOPT_SHARED_DIR; }
inline std::string parc_dir() { return shared_dir() + "/parc"; }

// A fresh folder under the build tree, removed by the destructor.
class ScratchDir {
 public:
  ScratchDir() {
    std::random_device rd;
    path_ = std::filesystem::path(MOTIONOPT_BINARY_DIR) / "io_test_scratch" /
            (std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// PARC's humanoid, loaded once.
inline const Model& humanoid() {
  static const Model model = load_mjcf(parc_dir() + "/humanoid.xml");
  return model;
}

inline const char* kPython = "/usr/bin/python3";

inline bool python_with_numpy() {
  static const bool ok = std::filesystem::exists(kPython) &&
                         std::system("/usr/bin/python3 -c 'import numpy' >/dev/null 2>&1") == 0;
  return ok;
}

// Runs a Python script; returns its exit code and puts stdout+stderr in *output.
inline int run_python(const ScratchDir& dir, const std::string& script, std::string* output) {
  const std::string script_path = dir.file("script.py");
  const std::string out_path = dir.file("script.out");
  write_text(script_path, script);
  const std::string cmd =
      std::string(kPython) + " " + script_path + " > " + out_path + " 2>&1";
  int rc = std::system(cmd.c_str());
  *output = read_text(out_path);
  return rc;
}

}  // namespace motionopt::test

#define MOTIONOPT_REQUIRE_PYTHON_NUMPY()                                                \
  do {                                                                                 \
    if (!::motionopt::test::python_with_numpy()) {                                     \
      GTEST_SKIP() << "/usr/bin/python3 with numpy is missing; interop check skipped"; \
    }                                                                                  \
  } while (0)
