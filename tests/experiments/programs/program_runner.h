// Runs one experiment program into a fresh folder under the build tree and reads back what
// it wrote.
#pragma once

#include <cmath>
#include <cstdlib>
#include <sys/wait.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace motionopt::experiments::testing {

inline std::string output_dir(const std::string& program) {
  const auto dir = std::filesystem::path(MOTIONOPT_BINARY_DIR) / "test-output" / program;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

// Exit code of `exe args --out out_dir` (stdout and stderr to out_dir/log.txt).
inline int run_program(const std::string& exe, const std::string& args, const std::string& out) {
  std::filesystem::create_directories(out);
  const std::string cmd = "'" + exe + "' " + args + " --out '" + out + "' > '" + out +
                          "/log.txt' 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

inline std::string log_of(const std::string& out) {
  std::ifstream in(out + "/log.txt");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return text.size() > 4000 ? text.substr(text.size() - 4000) : text;
}

inline nlohmann::json load_results(const std::string& out) {
  std::ifstream in(out + "/results.json");
  if (!in) return nlohmann::json();
  return nlohmann::json::parse(in);
}

// A table's rows as column -> value maps.
inline std::vector<std::map<std::string, nlohmann::json>> table_rows(const nlohmann::json& results,
                                                                     const std::string& table) {
  std::vector<std::map<std::string, nlohmann::json>> rows;
  if (!results.contains("tables") || !results["tables"].contains(table)) return rows;
  const auto& t = results["tables"][table];
  for (const auto& r : t["rows"]) {
    std::map<std::string, nlohmann::json> row;
    for (size_t i = 0; i < t["columns"].size(); ++i) row[t["columns"][i]] = r[i];
    rows.push_back(row);
  }
  return rows;
}

// Every numeric cell is a JSON number (non-finite values are written as strings).
inline void expect_all_finite(const nlohmann::json& results, const std::string& table,
                              const std::vector<std::string>& numeric_columns) {
  for (const auto& row : table_rows(results, table)) {
    for (const auto& c : numeric_columns) {
      ASSERT_TRUE(row.count(c)) << table << ": no column " << c;
      EXPECT_TRUE(row.at(c).is_number() && std::isfinite(row.at(c).get<double>()))
          << table << "." << c << " = " << row.at(c).dump();
    }
  }
}

inline void expect_files(const std::string& out, const std::vector<std::string>& files) {
  for (const auto& f : files) {
    const auto path = std::filesystem::path(out) / f;
    EXPECT_TRUE(std::filesystem::exists(path)) << path;
    if (std::filesystem::exists(path)) {
      EXPECT_GT(std::filesystem::file_size(path), 0u) << path;
    }
  }
}

// A test suite over one `--quick` run of a program, made once in SetUpTestSuite. `Suite`
// derives from QuickRun<Suite> and names the program: static constexpr const char* kProgram
// (its output folder) and kExe (the binary).
template <typename Suite>
class QuickRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    out_ = new std::string(output_dir(Suite::kProgram));
    exit_code_ = run_program(Suite::kExe, "--quick", *out_);
    results_ = new nlohmann::json(load_results(*out_));
  }
  static void TearDownTestSuite() {
    delete out_;
    delete results_;
    out_ = nullptr;
    results_ = nullptr;
  }
  static inline std::string* out_ = nullptr;
  static inline int exit_code_ = -1;
  static inline nlohmann::json* results_ = nullptr;
};

}  // namespace motionopt::experiments::testing
