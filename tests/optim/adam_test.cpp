#include "optim/adam.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace motionopt {
namespace {

// f(x) = sum_i a_i (x_i - c_i)^2
class Quadratic : public FirstOrderFunction {
 public:
  std::vector<double> a{1.0, 10.0, 0.1}, c{1.0, -2.0, 0.5};
  int evaluations = 0;
  double nan_after = std::numeric_limits<double>::infinity();  // evaluations before NaN
  int num_parameters() const override { return 3; }
  bool evaluate(const double* x, double* cost, double* g, std::string* error) override {
    ++evaluations;
    *cost = 0;
    for (int i = 0; i < 3; ++i) {
      *cost += a[i] * (x[i] - c[i]) * (x[i] - c[i]);
      if (g) g[i] = 2 * a[i] * (x[i] - c[i]);
    }
    if (evaluations > nan_after) {
      *error = "JERK_LOSS is NaN";
      return false;
    }
    return true;
  }
};

TEST(Adam, FirstStepMovesEveryCoordinateByTheLearningRate) {
  // After one bias-corrected step m_hat = g and v_hat = g^2: x moves by lr * g / (|g| + eps).
  Quadratic f;
  AdamOptions o;
  o.max_iterations = 1;
  o.learning_rate = 0.01;
  std::vector<double> x{0.0, 0.0, 0.0};
  adam_minimize(f, o, x);
  for (int i = 0; i < 3; ++i) {
    const double g = 2 * f.a[i] * (0.0 - f.c[i]);
    EXPECT_NEAR(x[i], -0.01 * g / (std::abs(g) + 1e-8), 1e-15) << i;
  }
}

TEST(Adam, SecondStepFollowsPyTorchsUpdate) {
  Quadratic f;
  AdamOptions o;
  o.max_iterations = 2;
  o.learning_rate = 0.1;
  std::vector<double> x{0.0, 0.0, 0.0};
  adam_minimize(f, o, x);
  // Replay the two steps by hand with PyTorch's formulas.
  for (int i = 0; i < 3; ++i) {
    double xi = 0, m = 0, v = 0;
    for (int k = 1; k <= 2; ++k) {
      const double g = 2 * f.a[i] * (xi - f.c[i]);
      m = 0.9 * m + 0.1 * g;
      v = 0.999 * v + 0.001 * g * g;
      const double denom = std::sqrt(v) / std::sqrt(1 - std::pow(0.999, k)) + 1e-8;
      xi -= 0.1 / (1 - std::pow(0.9, k)) * m / denom;
    }
    EXPECT_NEAR(x[i], xi, 1e-14) << i;  // pow vs running products
  }
}

TEST(Adam, ConvergesOnAQuadraticAndReportsCallbacks) {
  Quadratic f;
  AdamOptions o;
  o.max_iterations = 3000;
  o.learning_rate = 0.05;
  int calls = 0;
  o.callback = [&](const AdamIterationSummary& it) {
    EXPECT_EQ(it.iteration, calls++);
    return true;
  };
  std::vector<double> x{5.0, 5.0, 5.0};
  const AdamSummary s = adam_minimize(f, o, x);
  EXPECT_EQ(s.termination, AdamTermination::kMaxIterations);
  EXPECT_EQ(s.iterations, 3000);
  EXPECT_EQ(calls, 3000);
  EXPECT_LT(s.last_cost, 1e-6 * s.initial_cost);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(x[i], f.c[i], 1e-2);
  EXPECT_NE(s.brief_report().find("max iterations"), std::string::npos);
}

TEST(Adam, NumericalFailureReturnsTheLastFiniteIterate) {
  Quadratic f;
  f.nan_after = 5;  // the 6th evaluation fails
  AdamOptions o;
  o.max_iterations = 100;
  std::vector<double> x{0.0, 0.0, 0.0};
  std::vector<std::vector<double>> seen;
  o.callback = [&](const AdamIterationSummary&) { return true; };
  // Record the iterates by running 5 clean steps separately.
  Quadratic clean;
  AdamOptions o5 = o;
  o5.max_iterations = 4;
  std::vector<double> x5{0.0, 0.0, 0.0};
  adam_minimize(clean, o5, x5);  // x after 4 steps = 5th evaluated iterate
  const AdamSummary s = adam_minimize(f, o, x);
  EXPECT_EQ(s.termination, AdamTermination::kNumericalFailure);
  EXPECT_NE(s.message.find("JERK_LOSS"), std::string::npos) << s.message;
  EXPECT_EQ(s.iterations, 5);
  EXPECT_EQ(x, x5);
}

TEST(Adam, CallbackCanStop) {
  Quadratic f;
  AdamOptions o;
  o.callback = [](const AdamIterationSummary& it) { return it.iteration < 3; };
  std::vector<double> x{0.0, 0.0, 0.0};
  const AdamSummary s = adam_minimize(f, o, x);
  EXPECT_EQ(s.termination, AdamTermination::kUserStop);
  EXPECT_EQ(s.iterations, 3);
}

TEST(Adam, OptionsSayWhyTheyAreInvalid) {
  AdamOptions o;
  EXPECT_EQ(o.invalid_reason(), "");
  o.beta2 = 1.0;
  EXPECT_NE(o.invalid_reason().find("beta2"), std::string::npos);
  Quadratic f;
  std::vector<double> x(3, 0.0);
  EXPECT_THROW(adam_minimize(f, o, x), std::invalid_argument);
  o = AdamOptions();
  o.learning_rate = -1;
  EXPECT_NE(o.invalid_reason().find("learning_rate"), std::string::npos);
  o = AdamOptions();
  std::vector<double> wrong(2, 0.0);
  EXPECT_THROW(adam_minimize(f, o, wrong), std::invalid_argument);
}

}  // namespace
}  // namespace motionopt
