#include "optim/adam.h"

#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace motionopt {

std::string AdamOptions::invalid_reason() const {
  auto bad = [](const char* field, double value, const char* expected) {
    std::ostringstream s;
    s << "AdamOptions: " << field << " = " << value << ", expected " << expected;
    return s.str();
  };
  if (max_iterations < 0) return bad("max_iterations", max_iterations, ">= 0");
  if (!(learning_rate > 0.0) || !std::isfinite(learning_rate))
    return bad("learning_rate", learning_rate, "a finite value > 0");
  if (!(beta1 >= 0.0 && beta1 < 1.0)) return bad("beta1", beta1, "a value in [0, 1)");
  if (!(beta2 >= 0.0 && beta2 < 1.0)) return bad("beta2", beta2, "a value in [0, 1)");
  if (!(epsilon >= 0.0) || !std::isfinite(epsilon))
    return bad("epsilon", epsilon, "a finite value >= 0");
  return {};
}

std::string AdamSummary::brief_report() const {
  std::ostringstream s;
  const char* why = termination == AdamTermination::kMaxIterations      ? "max iterations"
                    : termination == AdamTermination::kNumericalFailure ? "numerical failure"
                                                                        : "stopped by callback";
  s << "Adam: " << why << " after " << iterations << " steps, cost " << initial_cost << " -> "
    << last_cost << " (" << total_seconds << " s)";
  if (!message.empty()) s << ": " << message;
  return s.str();
}

AdamSummary adam_minimize(FirstOrderFunction& f, const AdamOptions& options,
                          std::vector<double>& x) {
  if (const std::string why = options.invalid_reason(); !why.empty())
    throw std::invalid_argument(why);
  const int n = f.num_parameters();
  if (static_cast<int>(x.size()) != n) {
    throw std::invalid_argument("adam_minimize: x has " + std::to_string(x.size()) +
                                " entries, the function takes " + std::to_string(n));
  }
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  std::vector<double> m(n, 0.0), v(n, 0.0), g(n, 0.0), previous = x;
  AdamSummary summary;
  const double b1 = options.beta1, b2 = options.beta2;
  double b1_power = 1.0, b2_power = 1.0;
  for (int k = 0; k < options.max_iterations; ++k) {
    double cost = 0.0;
    std::string error;
    bool ok = f.evaluate(x.data(), &cost, g.data(), &error);
    // Four running sums in a fixed order: a single one is a chain of dependent additions.
    double g2_lanes[4] = {0.0, 0.0, 0.0, 0.0};
    int i = 0;
    for (; i + 4 <= n; i += 4)
      for (int lane = 0; lane < 4; ++lane) g2_lanes[lane] += g[i + lane] * g[i + lane];
    for (; i < n; ++i) g2_lanes[0] += g[i] * g[i];
    const double g2 = (g2_lanes[0] + g2_lanes[1]) + (g2_lanes[2] + g2_lanes[3]);
    if (ok && (!std::isfinite(cost) || !std::isfinite(g2))) {
      ok = false;
      error = "non-finite cost or gradient";
    }
    if (!ok) {
      summary.termination = AdamTermination::kNumericalFailure;
      summary.message = "iteration " + std::to_string(k) + ": " + error;
      if (k > 0) x = previous;  // the last iterate that evaluated finitely
      break;
    }
    if (k == 0) summary.initial_cost = cost;
    summary.last_cost = cost;
    if (options.callback) {
      AdamIterationSummary it;
      it.iteration = k;
      it.cost = cost;
      it.gradient_norm = std::sqrt(g2);
      it.elapsed_seconds = std::chrono::duration<double>(Clock::now() - start).count();
      if (!options.callback(it)) {
        summary.termination = AdamTermination::kUserStop;
        break;
      }
    }
    b1_power *= b1;
    b2_power *= b2;
    const double step = options.learning_rate / (1.0 - b1_power);
    const double bias2_sqrt = std::sqrt(1.0 - b2_power);
    // The step is written to the spare buffer, which then trades places with x: `previous`
    // keeps this iterate without a copy.
    for (int j = 0; j < n; ++j) {
      m[j] = b1 * m[j] + (1.0 - b1) * g[j];
      v[j] = b2 * v[j] + (1.0 - b2) * g[j] * g[j];
      previous[j] = x[j] - step * m[j] / (std::sqrt(v[j]) / bias2_sqrt + options.epsilon);
    }
    x.swap(previous);
    summary.iterations = k + 1;
  }
  summary.total_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return summary;
}

}  // namespace motionopt
