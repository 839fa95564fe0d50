// The optimizer's log as the viewer plots it: JSON lines, one object per logged iteration,
// {"iteration": 10, "TOTAL": 1.5, "terms": {"penetration": 0.2, ...}}. Numbers beside
// "iteration" at the top level count as terms too, so a flat
// {"iteration": 10, "TOTAL": 1.5, "penetration": 0.2} reads the same; so does an object
// under "losses". The optimizer's own log (PARC's keys: "Iteration", "Time (min)",
// "TOTAL WEIGHTED LOSS", the terms) reads the same, its total as "TOTAL". Other fields
// (strings, arrays) are ignored.
#pragma once

#include <string>
#include <vector>

namespace motionopt {

struct LossLog {
  std::vector<std::string> terms;           // first-seen order; "TOTAL" first when present
  std::vector<double> iterations;           // one per line
  std::vector<std::vector<double>> values;  // values[k][i]: term k at line i; NaN if absent
};

// Throws std::runtime_error naming the file and line for a line that is not a JSON object
// or lacks a numeric "iteration".
LossLog read_loss_log(const std::string& path);
LossLog parse_loss_log(const std::string& text, const std::string& source_name);

}  // namespace motionopt
