// Runs the built `motionopt` binary (MOTIONOPT_CLI) for end-to-end tests.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace motionopt::testing {

struct CliResult {
  int exit_code = -1;
  std::string out, err;
  // stderr lines that are not empty.
  std::vector<std::string> err_lines() const {
    std::vector<std::string> lines;
    std::istringstream in(err);
    for (std::string line; std::getline(in, line);)
      if (!line.empty()) lines.push_back(line);
    return lines;
  }
};

inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// A fresh folder per test (tests may run in parallel processes).
inline std::filesystem::path test_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("motionopt_" + std::string(info->test_suite_name()) + "_" +
                                     info->name() + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string read_all(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline CliResult run_cli(const std::vector<std::string>& args, const std::string& env = "") {
  static int counter = 0;
  const auto base = std::filesystem::temp_directory_path() /
                    ("motionopt_cli_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  std::string command = env + (env.empty() ? "" : " ") + shell_quote(MOTIONOPT_CLI);
  for (const std::string& a : args) command += " " + shell_quote(a);
  command += " >" + shell_quote(base.string() + ".out") + " 2>" + shell_quote(base.string() + ".err") +
             " </dev/null";
  const int status = std::system(command.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_all(base.string() + ".out");
  r.err = read_all(base.string() + ".err");
  std::filesystem::remove(base.string() + ".out");
  std::filesystem::remove(base.string() + ".err");
  return r;
}

inline nlohmann::json read_json(const std::filesystem::path& path) {
  return nlohmann::json::parse(read_all(path));
}

inline std::string shared(const std::string& relative) {
  return std::string(MOTIONOPT_SHARED_DIR) + "/" + relative;
}

// Relative difference with an absolute floor, for PARC's float32 numbers.
inline void expect_close(double actual, double expected, double rel, double abs_floor,
                         const std::string& what) {
  EXPECT_LE(std::abs(actual - expected), rel * std::abs(expected) + abs_floor)
      << what << ": " << actual << " vs " << expected;
}

}  // namespace motionopt::testing
