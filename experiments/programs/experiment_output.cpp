#include "experiments/programs/experiment_output.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#ifndef MOTIONOPT_SHARED_DIR
#define MOTIONOPT_SHARED_DIR "../shared"
#endif

namespace motionopt::experiments {
namespace {

std::string format_cell(const Cell& cell) {
  if (const auto* s = std::get_if<std::string>(&cell)) return *s;
  if (const auto* i = std::get_if<std::int64_t>(&cell)) return std::to_string(*i);
  const double v = std::get<double>(cell);
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", v);
  return buffer;
}

// CSV keeps full precision so that files can be compared and re-plotted exactly.
std::string format_csv_cell(const Cell& cell) {
  if (const auto* s = std::get_if<std::string>(&cell)) {
    if (s->find_first_of(",\"\n") == std::string::npos) return *s;
    std::string quoted = "\"";
    for (char c : *s) {
      if (c == '"') quoted += '"';
      quoted += c;
    }
    return quoted + "\"";
  }
  if (std::holds_alternative<std::int64_t>(cell)) return format_cell(cell);
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", std::get<double>(cell));
  return buffer;
}

void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path.string() + ": cannot open for writing");
  out << text;
}

double read_status_kib(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::string prefix = std::string(key) + ":";
  while (std::getline(in, line)) {
    if (line.rfind(prefix, 0) == 0) return std::atof(line.c_str() + prefix.size());
  }
  return 0.0;
}

}  // namespace

void Table::add_row(std::vector<Cell> row) {
  if (row.size() != columns.size()) {
    throw std::invalid_argument("table " + name + ": row has " + std::to_string(row.size()) +
                                " cells, expected " + std::to_string(columns.size()));
  }
  rows.push_back(std::move(row));
}

nlohmann::json Table::to_json() const {
  nlohmann::json j;
  j["title"] = title;
  j["columns"] = columns;
  j["timing_columns"] = timing_columns;
  nlohmann::json out_rows = nlohmann::json::array();
  for (const auto& row : rows) {
    nlohmann::json r = nlohmann::json::array();
    for (const auto& cell : row) {
      if (const auto* s = std::get_if<std::string>(&cell)) {
        r.push_back(*s);
      } else if (const auto* i = std::get_if<std::int64_t>(&cell)) {
        r.push_back(*i);
      } else {
        const double v = std::get<double>(cell);
        // JSON has no NaN/inf: write them as strings so readers see them explicitly.
        if (std::isfinite(v)) {
          r.push_back(v);
        } else {
          r.push_back(format_cell(cell));
        }
      }
    }
    out_rows.push_back(r);
  }
  j["rows"] = out_rows;
  return j;
}

std::string Table::to_markdown() const {
  std::ostringstream out;
  if (!title.empty()) out << "### " << title << "\n\n";
  out << "|";
  for (const auto& c : columns) out << " " << c << " |";
  out << "\n|";
  for (size_t i = 0; i < columns.size(); ++i) out << " --- |";
  out << "\n";
  for (const auto& row : rows) {
    out << "|";
    for (const auto& cell : row) out << " " << format_cell(cell) << " |";
    out << "\n";
  }
  return out.str();
}

std::string Table::to_csv() const {
  std::ostringstream out;
  for (size_t i = 0; i < columns.size(); ++i) out << (i ? "," : "") << columns[i];
  out << "\n";
  for (const auto& row : rows) {
    for (size_t i = 0; i < row.size(); ++i) out << (i ? "," : "") << format_csv_cell(row[i]);
    out << "\n";
  }
  return out.str();
}

void write_results(const std::string& out_dir, const std::string& program,
                   const nlohmann::json& config, const std::vector<Table>& tables,
                   const std::string& notes) {
  const std::filesystem::path dir(out_dir);
  std::filesystem::create_directories(dir);
  nlohmann::json j;
  j["program"] = program;
  j["config"] = config.is_null() ? nlohmann::json::object() : config;
  j["tables"] = nlohmann::json::object();
  std::ostringstream md;
  md << "## " << program << "\n\n";
  if (!notes.empty()) md << notes << "\n\n";
  for (const auto& table : tables) {
    j["tables"][table.name] = table.to_json();
    write_file(dir / (table.name + ".csv"), table.to_csv());
    write_file(dir / (table.name + ".md"), table.to_markdown());
    md << table.to_markdown() << "\n";
  }
  j["notes"] = notes;
  j["peak_rss_mib"] = peak_rss_mib();
  // Threads TBB would use here (a ThreadLimit in force lowers it).
  j["max_concurrency"] = tbb::this_task_arena::max_concurrency();
  write_file(dir / "results.json", j.dump(1) + "\n");
  write_file(dir / "results.md", md.str());
}

std::string shared_dir() {
  if (const char* env = std::getenv("MOTIONOPT_SHARED_DIR"); env && *env) return env;
  return MOTIONOPT_SHARED_DIR;
}

double peak_rss_mib() { return read_status_kib("VmHWM") / 1024.0; }
double current_rss_mib() { return read_status_kib("VmRSS") / 1024.0; }
void reset_peak_rss() { std::ofstream("/proc/self/clear_refs") << "5"; }

struct ThreadLimit::Impl {
  std::unique_ptr<tbb::global_control> control;
};

ThreadLimit::ThreadLimit(int threads) : impl_(std::make_unique<Impl>()) {
  if (threads > 0) {
    impl_->control = std::make_unique<tbb::global_control>(
        tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
  }
}
ThreadLimit::~ThreadLimit() = default;

PowerFit fit_power_law(const std::vector<double>& x, const std::vector<double>& y) {
  PowerFit fit;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t i = 0; i < std::min(x.size(), y.size()); ++i) {
    if (!(x[i] > 0) || !(y[i] > 0)) continue;
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
    ++fit.points;
  }
  if (fit.points < 2) return fit;
  const double n = fit.points;
  const double denom = n * sxx - sx * sx;
  if (std::abs(denom) < 1e-300) return fit;
  fit.exponent = (n * sxy - sx * sy) / denom;
  fit.coefficient = std::exp((sy - fit.exponent * sx) / n);
  return fit;
}

double percentile(std::vector<double> values, double pct) {
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  const double pos = std::clamp(pct, 0.0, 100.0) / 100.0 * (values.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (pos - lo) * (values[hi] - values[lo]);
}

int run_reporting_errors(const std::string& program, const std::function<int()>& run) {
  try {
    return run();
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return 1;
  }
}

}  // namespace motionopt::experiments
