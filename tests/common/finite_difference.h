// Finite-difference gradient checks shared by the test programs (header only).
//
//   EXPECT_TRUE(motionopt::testing::check_gradient(f, x, analytic_gradient));
//
// The check fails when any coordinate differs by more than
//   rel_tol * max(|analytic_i|, |numeric_i|) + abs_tol,
// when the analytic gradient is identically zero (a vacuous check: use expect_zero_gradient
// for places where zero is the answer), or when it is bit-identical to the numeric one (the
// "analytic" gradient was itself obtained numerically).
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <sstream>
#include <string>

namespace motionopt::testing {

using ScalarFunction = std::function<double(const Eigen::VectorXd&)>;

struct FiniteDifferenceOptions {
  double step = 1e-5;
  // Fourth-order central stencil (f(x-2h), f(x-h), f(x+h), f(x+2h)); false: plain
  // second-order central difference.
  bool fourth_order = true;
  double rel_tol = 1e-6;
  double abs_tol = 1e-8;
  int max_reported = 8;  // mismatching coordinates listed in the failure message
};

// Central differences of f at x, coordinate by coordinate.
inline Eigen::VectorXd central_difference(const ScalarFunction& f, const Eigen::VectorXd& x,
                                          double step, bool fourth_order = true) {
  Eigen::VectorXd gradient(x.size());
  Eigen::VectorXd probe = x;
  auto at = [&](Eigen::Index i, double offset) {
    probe[i] = x[i] + offset;
    const double value = f(probe);
    probe[i] = x[i];
    return value;
  };
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (fourth_order) {
      gradient[i] =
          (-at(i, 2 * step) + 8 * at(i, step) - 8 * at(i, -step) + at(i, -2 * step)) / (12 * step);
    } else {
      gradient[i] = (at(i, step) - at(i, -step)) / (2 * step);
    }
  }
  return gradient;
}

// Second-order central difference of a field of 3D points (an SDF's gradient, say):
// field(p) returns a double.
template <typename Field>
Eigen::Vector3d central_difference_3d(const Field& field, const Eigen::Vector3d& p, double step) {
  return central_difference([&](const Eigen::VectorXd& x) { return field(Eigen::Vector3d(x)); }, p,
                            step, false);
}

// name_of(i) labels coordinate i in failure messages (default: its index).
inline ::testing::AssertionResult check_gradient(
    const ScalarFunction& f, const Eigen::VectorXd& x, const Eigen::VectorXd& analytic,
    const FiniteDifferenceOptions& options = {},
    const std::function<std::string(Eigen::Index)>& name_of = nullptr) {
  if (analytic.size() != x.size())
    return ::testing::AssertionFailure()
           << "analytic gradient has " << analytic.size() << " entries, x has " << x.size();
  if (!analytic.allFinite()) return ::testing::AssertionFailure() << "analytic gradient not finite";
  if (analytic.cwiseAbs().maxCoeff() == 0.0)
    return ::testing::AssertionFailure() << "analytic gradient is identically zero (vacuous check)";
  const Eigen::VectorXd numeric = central_difference(f, x, options.step, options.fourth_order);
  if (numeric == analytic)
    return ::testing::AssertionFailure()
           << "analytic gradient is bit-identical to the finite differences (not analytic?)";
  std::ostringstream report;
  int failures = 0;
  double worst = 0.0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double error = std::abs(analytic[i] - numeric[i]);
    const double tolerance =
        options.rel_tol * std::max(std::abs(analytic[i]), std::abs(numeric[i])) + options.abs_tol;
    if (!(error <= tolerance)) {
      worst = std::max(worst, error);
      if (failures++ < options.max_reported)
        report << "\n  " << (name_of ? name_of(i) : std::to_string(i)) << ": analytic "
               << analytic[i] << ", numeric " << numeric[i] << ", error " << error;
    }
  }
  if (failures > 0)
    return ::testing::AssertionFailure()
           << failures << " of " << x.size() << " coordinates disagree (worst error " << worst
           << ")" << report.str();
  return ::testing::AssertionSuccess();
}

// For flat regions: the analytic gradient is exactly zero and so are the differences.
inline ::testing::AssertionResult expect_zero_gradient(const ScalarFunction& f,
                                                       const Eigen::VectorXd& x,
                                                       const Eigen::VectorXd& analytic,
                                                       double step = 1e-7) {
  if (analytic.cwiseAbs().maxCoeff() != 0.0)
    return ::testing::AssertionFailure()
           << "analytic gradient is not zero: " << analytic.transpose();
  const Eigen::VectorXd numeric = central_difference(f, x, step, false);
  if (numeric.cwiseAbs().maxCoeff() != 0.0)
    return ::testing::AssertionFailure()
           << "the function is not flat here: numeric " << numeric.transpose();
  return ::testing::AssertionSuccess();
}

}  // namespace motionopt::testing
