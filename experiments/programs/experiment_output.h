// What every experiment program shares: result tables written as CSV, Markdown and JSON,
// timing, memory and thread-count control. Numbers that depend on the machine (timings,
// resident memory) are marked as such so that two runs can be compared on the rest.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

namespace motionopt::experiments {

using Cell = std::variant<std::string, double, std::int64_t>;

struct Table {
  Table() = default;
  Table(std::string name_, std::string title_, std::vector<std::string> columns_,
        std::vector<std::string> timing_columns_ = {})
      : name(std::move(name_)),
        title(std::move(title_)),
        columns(std::move(columns_)),
        timing_columns(std::move(timing_columns_)) {}

  std::string name;                  // file stem: <out>/<name>.csv, <name>.md
  std::string title;                 // Markdown heading
  std::vector<std::string> columns;
  // Columns measured on the machine (time, throughput, resident memory); excluded from
  // determinism checks.
  std::vector<std::string> timing_columns;
  std::vector<std::vector<Cell>> rows;

  // Throws std::invalid_argument when the row width is not columns.size().
  void add_row(std::vector<Cell> row);
  nlohmann::json to_json() const;
  std::string to_markdown() const;
  std::string to_csv() const;
};

// Writes <out_dir>/<table>.csv and .md for every table, <out_dir>/results.json (program,
// config, all tables) and <out_dir>/results.md (every table). Creates out_dir.
void write_results(const std::string& out_dir, const std::string& program,
                   const nlohmann::json& config, const std::vector<Table>& tables,
                   const std::string& notes = "");

// Shared data folder: $MOTIONOPT_SHARED_DIR if set, else the compile-time default.
std::string shared_dir();

// What a program's main returns: run(), or 1 after "<program>: <what>" on stderr when it
// throws.
int run_reporting_errors(const std::string& program, const std::function<int()>& run);

// Peak and current resident set size of this process, MiB (Linux /proc/self/status).
double peak_rss_mib();
double current_rss_mib();
// Peak resident memory from now on: Linux resets VmHWM on "5" to /proc/self/clear_refs.
void reset_peak_rss();

// Limits TBB to `threads` workers while alive (threads <= 0: no limit).
class ThreadLimit {
 public:
  explicit ThreadLimit(int threads);
  ~ThreadLimit();
  ThreadLimit(const ThreadLimit&) = delete;
  ThreadLimit& operator=(const ThreadLimit&) = delete;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

// Least-squares fit y = c * x^k on log-log axes; points with x or y <= 0 are skipped.
struct PowerFit {
  double exponent = 0.0;
  double coefficient = 0.0;
  int points = 0;
};
PowerFit fit_power_law(const std::vector<double>& x, const std::vector<double>& y);

// Percentile (0..100) by linear interpolation on a copy; NaN for an empty input.
double percentile(std::vector<double> values, double pct);

}  // namespace motionopt::experiments
