// Adam, exactly as PyTorch's torch.optim.Adam with default settings (no weight decay, no
// amsgrad): at step k = 1, 2, ...
//   m = b1 m + (1 - b1) g,  v = b2 v + (1 - b2) g^2,
//   x -= (lr / (1 - b1^k)) * m / (sqrt(v) / sqrt(1 - b2^k) + eps).
// Knows nothing of kinematics: it minimises a FirstOrderFunction. Like PARC's loop, each
// iteration evaluates f at the current x (the value the callback sees) and then steps, so
// after max_iterations the returned x has not been evaluated yet.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "optim/first_order_function.h"

namespace motionopt {

struct AdamIterationSummary {
  int iteration = 0;  // 0-based, as PARC's loop counter
  double cost = 0.0;  // f at the iterate before this step
  double gradient_norm = 0.0;
  double elapsed_seconds = 0.0;
};

enum class AdamTermination { kMaxIterations, kNumericalFailure, kUserStop };

struct AdamOptions {
  int max_iterations = 200;
  double learning_rate = 1e-3;  // PARC's step_size
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-8;
  // Called after every evaluation; return false to stop.
  std::function<bool(const AdamIterationSummary&)> callback;

  // Empty when valid, else what is wrong (field, value, what was expected).
  std::string invalid_reason() const;
};

struct AdamSummary {
  AdamTermination termination = AdamTermination::kMaxIterations;
  int iterations = 0;  // steps taken
  double initial_cost = 0.0;
  double last_cost = 0.0;  // cost of the last evaluated iterate
  double total_seconds = 0.0;
  std::string message;  // why it stopped (the evaluation error on failure)
  std::string brief_report() const;
};

// Minimises f from x (num_parameters doubles), updating x in place. On a numerical failure x
// is the last iterate whose cost and gradient were finite. Throws std::invalid_argument
// when the options are invalid or x has the wrong size.
AdamSummary adam_minimize(FirstOrderFunction& f, const AdamOptions& options,
                          std::vector<double>& x);

}  // namespace motionopt
