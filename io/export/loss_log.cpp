#include "io/export/loss_log.h"

#include <algorithm>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace motionopt {
namespace {

void add_value(LossLog& log, std::map<std::string, size_t>& index, const std::string& term,
               double value) {
  auto it = index.find(term);
  if (it == index.end()) {
    it = index.emplace(term, log.terms.size()).first;
    log.terms.push_back(term);
    log.values.emplace_back(log.iterations.size(), std::numeric_limits<double>::quiet_NaN());
  }
  log.values[it->second].back() = value;
}

}  // namespace

LossLog parse_loss_log(const std::string& text, const std::string& source_name) {
  LossLog log;
  std::map<std::string, size_t> index;
  std::istringstream lines(text);
  std::string line;
  int line_number = 0;
  while (std::getline(lines, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = source_name + ":" + std::to_string(line_number);
    nlohmann::json entry = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (!entry.is_object()) throw std::runtime_error(where + ": expected a JSON object");
    // The optimizer writes PARC's logging keys ("Iteration", "TOTAL WEIGHTED LOSS").
    const char* iteration_key = entry.contains("Iteration") ? "Iteration" : "iteration";
    if (!entry.contains(iteration_key) || !entry[iteration_key].is_number()) {
      throw std::runtime_error(where + ": field 'iteration': expected a number");
    }
    log.iterations.push_back(entry[iteration_key].get<double>());
    for (auto& values : log.values) values.push_back(std::numeric_limits<double>::quiet_NaN());
    for (const auto& [key, value] : entry.items()) {
      if (key == iteration_key || key == "Time (min)" || key == "seconds") continue;
      if (value.is_number()) {
        add_value(log, index, key == "TOTAL WEIGHTED LOSS" ? "TOTAL" : key, value.get<double>());
      } else if ((key == "terms" || key == "losses") && value.is_object()) {
        for (const auto& [term, term_value] : value.items()) {
          if (term_value.is_number()) add_value(log, index, term, term_value.get<double>());
        }
      }
    }
  }
  // TOTAL first, the rest in first-seen order.
  for (size_t k = 1; k < log.terms.size(); ++k) {
    if (log.terms[k] == "TOTAL") {
      std::rotate(log.terms.begin(), log.terms.begin() + k, log.terms.begin() + k + 1);
      std::rotate(log.values.begin(), log.values.begin() + k, log.values.begin() + k + 1);
      break;
    }
  }
  return log;
}

LossLog read_loss_log(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the loss log");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_loss_log(text.str(), path);
}

}  // namespace motionopt
