#include "optim/lbfgs.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>

namespace motionopt {
namespace {

// f(x) = sum_i a_i (x_i - c_i)^2 + softplus(x_i - c_i) + softplus(c_i - x_i): smooth, strictly
// convex, minimum at x = c, curvatures a_i spanning five orders of magnitude.
class IllConditioned : public FirstOrderFunction {
 public:
  explicit IllConditioned(int n) : a(n), c(n) {
    for (int i = 0; i < n; ++i) {
      a[i] = std::pow(10.0, -2.0 + 5.0 * i / std::max(1, n - 1));
      c[i] = std::sin(1.0 + i);
    }
  }
  std::vector<double> a, c;
  int evaluations = 0;
  double nan_beyond = std::numeric_limits<double>::infinity();  // NaN where any x_i > this
  int num_parameters() const override { return static_cast<int>(a.size()); }
  bool evaluate(const double* x, double* cost, double* g, std::string* error) override {
    ++evaluations;
    *cost = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const double d = x[i] - c[i];
      if (x[i] > nan_beyond) {
        *error = "non-finite value of JERK_LOSS (nan)";
        return false;
      }
      *cost += a[i] * d * d + std::log1p(std::exp(d)) + std::log1p(std::exp(-d));
      if (g) g[i] = 2 * a[i] * d + 1 / (1 + std::exp(-d)) - 1 / (1 + std::exp(d));
    }
    return true;
  }
  double minimum() const { return a.size() * 2 * std::log(2.0); }
};

class LbfgsScalings : public ::testing::TestWithParam<LbfgsScaling> {};

TEST_P(LbfgsScalings, ReachTheMinimumOfASmoothConvexFunction) {
  IllConditioned f(40);
  std::vector<double> x(40, 3.0);
  LbfgsOptions o;
  o.scaling = GetParam();
  o.max_iterations = 500;
  o.function_tolerance = 0.0;
  o.gradient_tolerance = 1e-9;
  const LbfgsSummary s = lbfgs_minimize(f, o, x);
  EXPECT_EQ(s.termination, LbfgsTermination::kConverged) << s.brief_report();
  // Gradient 1e-9 at condition number 1e5 leaves x within ~1e-5 (measured 1.2e-6) and the
  // cost within ~1e-11 (measured 2.5e-12) of the minimum.
  for (int i = 0; i < 40; ++i) EXPECT_NEAR(x[i], f.c[i], 1e-5) << i;
  EXPECT_NEAR(s.last_cost, f.minimum(), 1e-10);
  EXPECT_EQ(s.evaluations, f.evaluations);
  EXPECT_GT(s.iterations, 0);
  // Far fewer evaluations than steepest descent would need at condition number 1e5 (~1e5).
  EXPECT_LT(s.evaluations, 1000) << s.brief_report();
}

INSTANTIATE_TEST_SUITE_P(Both, LbfgsScalings,
                         ::testing::Values(LbfgsScaling::kScalar, LbfgsScaling::kGradientRms));

// The same function with each coordinate in its own unit (x_i = u_i z_i).
class InOtherUnits : public FirstOrderFunction {
 public:
  InOtherUnits(FirstOrderFunction& f, std::vector<double> unit) : f_(f), unit_(std::move(unit)) {}
  int num_parameters() const override { return f_.num_parameters(); }
  bool evaluate(const double* z, double* cost, double* g, std::string* error) override {
    std::vector<double> x(unit_.size());
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = z[i] * unit_[i];
    if (!f_.evaluate(x.data(), cost, g, error)) return false;
    if (g)
      for (std::size_t i = 0; i < x.size(); ++i) g[i] *= unit_[i];
    return true;
  }

 private:
  FirstOrderFunction& f_;
  std::vector<double> unit_;
};

// Units from 0.1 to 10 (PARC's metres and radians) multiply the condition number by 1e4
// for a scalar H0; the gradient-rms diagonal undoes much of it.
TEST(Lbfgs, GradientRmsScalingCopesWithMixedUnits) {
  const int n = 40;
  std::vector<double> unit(n);
  for (int i = 0; i < n; ++i) unit[i] = std::pow(10.0, std::cos(2.3 * i));
  auto run = [&](LbfgsScaling scaling) {
    IllConditioned f(n);
    InOtherUnits g(f, unit);
    std::vector<double> z(n);
    for (int i = 0; i < n; ++i) z[i] = 3.0 / unit[i];
    LbfgsOptions o;
    o.scaling = scaling;
    o.max_iterations = 20000;
    // Stop within 1e-6 of the minimum (f(c) = 2 log 2 per coordinate).
    o.callback = [&](const LbfgsIterationSummary& it) { return it.cost > f.minimum() + 1e-6; };
    const LbfgsSummary s = lbfgs_minimize(g, o, z);
    std::cout << "  " << (scaling == LbfgsScaling::kScalar ? "scalar" : "gradient rms")
              << " H0: " << s.brief_report() << "\n";
    return s;
  };
  // Measured: scalar H0 stalls 1e-6 above the minimum after 6996 evaluations (its steps stop
  // changing the cost); the diagonal gets there in 76.
  const LbfgsSummary scalar = run(LbfgsScaling::kScalar);
  const LbfgsSummary rms = run(LbfgsScaling::kGradientRms);
  EXPECT_EQ(rms.termination, LbfgsTermination::kUserStop) << "reached the minimum";
  EXPECT_LT(10 * rms.evaluations, scalar.evaluations);
}

TEST(Lbfgs, StopsAtTheFirstFailedEvaluationWithItsError) {
  IllConditioned f(5);
  for (double& c : f.c) c = 5.0;
  f.nan_beyond = 0.3;  // the line search of some step must try a point beyond it
  std::vector<double> x(5, 0.0);
  LbfgsOptions o;
  int failed_at = 0;
  o.callback = [&](const LbfgsIterationSummary& it) {
    failed_at = it.evaluations;
    return true;
  };
  const LbfgsSummary s = lbfgs_minimize(f, o, x);
  EXPECT_EQ(s.termination, LbfgsTermination::kNumericalFailure);
  EXPECT_NE(s.message.find("JERK_LOSS"), std::string::npos) << s.message;
  EXPECT_EQ(f.evaluations, s.evaluations) << "no evaluation after the failure";
  EXPECT_GT(f.evaluations, failed_at);
  for (double v : x) EXPECT_LE(v, 0.3) << "x is an accepted iterate";
}

TEST(Lbfgs, AFailureLaterReturnsTheLastAcceptedIterate) {
  IllConditioned f(5);
  for (double& c : f.c) c = 2.0;
  f.nan_beyond = 1.5;  // reached after some accepted steps
  std::vector<double> x(5, 0.0);
  LbfgsOptions o;
  std::vector<double> last_seen;
  double last_cost = 0;
  o.callback = [&](const LbfgsIterationSummary& it) {
    last_seen.assign(it.x, it.x + 5);
    last_cost = it.cost;
    return true;
  };
  const LbfgsSummary s = lbfgs_minimize(f, o, x);
  ASSERT_EQ(s.termination, LbfgsTermination::kNumericalFailure) << s.brief_report();
  EXPECT_GT(s.iterations, 0);
  EXPECT_EQ(x, last_seen);
  EXPECT_EQ(s.last_cost, last_cost);
  double cost = 0;
  std::string error;
  ASSERT_TRUE(f.evaluate(x.data(), &cost, nullptr, &error));
  EXPECT_EQ(cost, s.last_cost);
  EXPECT_LT(cost, s.initial_cost);
}

TEST(Lbfgs, CallbackSeesEveryAcceptedIterateAndCanStop) {
  IllConditioned f(10);
  std::vector<double> x(10, 3.0);
  LbfgsOptions o;
  std::vector<double> costs;
  o.callback = [&](const LbfgsIterationSummary& it) {
    EXPECT_EQ(it.iteration, static_cast<int>(costs.size()));
    double cost = 0;
    std::string error;
    IllConditioned g(10);
    g.evaluate(it.x, &cost, nullptr, &error);
    EXPECT_EQ(cost, it.cost) << "it.x is the iterate whose cost is reported";
    costs.push_back(it.cost);
    return costs.size() < 4;
  };
  const LbfgsSummary s = lbfgs_minimize(f, o, x);
  EXPECT_EQ(s.termination, LbfgsTermination::kUserStop);
  ASSERT_EQ(costs.size(), 4u);
  EXPECT_EQ(s.iterations, 3);
  for (std::size_t k = 1; k < costs.size(); ++k) EXPECT_LT(costs[k], costs[k - 1]);
  EXPECT_EQ(s.last_cost, costs.back());
}

TEST(Lbfgs, MaxIterationsIsHonoured) {
  IllConditioned f(30);
  std::vector<double> x(30, 3.0);
  LbfgsOptions o;
  o.max_iterations = 3;
  const LbfgsSummary s = lbfgs_minimize(f, o, x);
  EXPECT_EQ(s.termination, LbfgsTermination::kMaxIterations) << s.brief_report();
  EXPECT_EQ(s.iterations, 3);
}

TEST(Lbfgs, RejectsBadOptionsAndSizes) {
  IllConditioned f(3);
  std::vector<double> x(3, 0.0);
  LbfgsOptions o;
  o.memory = 0;
  EXPECT_NE(o.invalid_reason().find("memory"), std::string::npos);
  EXPECT_THROW(lbfgs_minimize(f, o, x), std::invalid_argument);
  o = LbfgsOptions();
  o.function_tolerance = std::nan("");
  EXPECT_NE(o.invalid_reason().find("function_tolerance"), std::string::npos);
  o = LbfgsOptions();
  o.scaling_decay = 1.0;
  EXPECT_NE(o.invalid_reason().find("scaling_decay"), std::string::npos);
  o = LbfgsOptions();
  std::vector<double> wrong(4, 0.0);
  EXPECT_THROW(lbfgs_minimize(f, o, wrong), std::invalid_argument);
}

}  // namespace
}  // namespace motionopt
