#include "optim/lbfgs.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace motionopt {
namespace {

using Clock = std::chrono::steady_clock;

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

double max_abs(const std::vector<double>& a) {
  double m = 0.0;
  for (double v : a) m = std::max(m, std::abs(v));
  return m;
}

// f at x with its gradient; false (and `error`) when it fails or is not finite.
bool evaluate_finite(FirstOrderFunction& f, const std::vector<double>& x, double* cost,
                     std::vector<double>& g, std::string* error) {
  if (!f.evaluate(x.data(), cost, g.data(), error)) return false;
  if (!std::isfinite(*cost)) {
    *error = "non-finite cost";
    return false;
  }
  for (double v : g) {
    if (!std::isfinite(v)) {
      *error = "non-finite gradient";
      return false;
    }
  }
  return true;
}

// The last `memory` curvature pairs (s, y) and 1 / s'y, oldest first in ring order.
class CurvaturePairs {
 public:
  CurvaturePairs(int memory, int n)
      : s_(memory, std::vector<double>(n)),
        y_(memory, std::vector<double>(n)),
        rho_(memory),
        alpha_(memory) {}
  void clear() { size_ = 0; }
  int size() const { return size_; }
  // Keeps the pair only when s'y > 0 (a kink can give s'y <= 0: the inverse-Hessian estimate
  // would lose positive definiteness).
  bool push(const std::vector<double>& s, const std::vector<double>& y) {
    const double sy = dot(s, y), yy = dot(y, y);
    if (!(sy > 1e-12 * std::sqrt(dot(s, s) * yy)) || !(yy > 0.0)) return false;
    const int slot = (first_ + size_) % capacity();
    if (size_ == capacity())
      first_ = (first_ + 1) % capacity();
    else
      ++size_;
    s_[slot] = s;
    y_[slot] = y;
    rho_[slot] = 1.0 / sy;
    return true;
  }
  // d = -H g by the two-loop recursion with H0 = gamma diag(h0): gamma = s'y / y'diag(h0)y of
  // the newest pair (Barzilai-Borwein in h0's metric), else `initial_gamma`.
  void direction(const std::vector<double>& g, const std::vector<double>& h0, double initial_gamma,
                 std::vector<double>& d) {
    d = g;
    for (int k = size_ - 1; k >= 0; --k) {
      const int i = (first_ + k) % capacity();
      alpha_[i] = rho_[i] * dot(s_[i], d);
      for (std::size_t j = 0; j < d.size(); ++j) d[j] -= alpha_[i] * y_[i][j];
    }
    double gamma = initial_gamma;
    if (size_ > 0) {
      const int newest = (first_ + size_ - 1) % capacity();
      double yhy = 0.0;
      for (std::size_t j = 0; j < d.size(); ++j) yhy += y_[newest][j] * h0[j] * y_[newest][j];
      gamma = 1.0 / (rho_[newest] * yhy);
    }
    for (std::size_t j = 0; j < d.size(); ++j) d[j] *= gamma * h0[j];
    for (int k = 0; k < size_; ++k) {
      const int i = (first_ + k) % capacity();
      const double beta = rho_[i] * dot(y_[i], d);
      for (std::size_t j = 0; j < d.size(); ++j) d[j] += s_[i][j] * (alpha_[i] - beta);
    }
    for (double& v : d) v = -v;
  }

 private:
  int capacity() const { return static_cast<int>(rho_.size()); }
  std::vector<std::vector<double>> s_, y_;
  std::vector<double> rho_, alpha_;
  int first_ = 0, size_ = 0;
};

// h0 = 1 / (sqrt(v) + eps): v is the running mean of the squared gradient, from zero, as
// Adam's second moment (its bias correction is one factor for all coordinates, which the
// Barzilai-Borwein factor absorbs); eps = 1e-8 of the largest sqrt(v), so that h0 does not
// depend on f's scale. kScalar: h0 = 1.
class DiagonalScaling {
 public:
  DiagonalScaling(const LbfgsOptions& o, int n)
      : on_(o.scaling == LbfgsScaling::kGradientRms),
        decay_(o.scaling_decay),
        v_(n, 0.0),
        h0_(n, 1.0) {}
  const std::vector<double>& h0() const { return h0_; }
  void add(const std::vector<double>& g) {
    if (!on_) return;
    double largest = 0.0;
    for (std::size_t j = 0; j < g.size(); ++j) {
      v_[j] = decay_ * v_[j] + (1.0 - decay_) * g[j] * g[j];
      largest = std::max(largest, v_[j]);
    }
    const double eps = 1e-8 * std::sqrt(largest);
    if (!(eps > 0.0)) return;  // zero gradient: keep h0 (the run converges anyway)
    for (std::size_t j = 0; j < g.size(); ++j) h0_[j] = 1.0 / (std::sqrt(v_[j]) + eps);
  }

 private:
  bool on_;
  double decay_;
  std::vector<double> v_, h0_;
};

}  // namespace

std::string LbfgsOptions::invalid_reason() const {
  auto bad = [](const char* field, double value, const char* expected) {
    std::ostringstream s;
    s << "LbfgsOptions: " << field << " = " << value << ", expected " << expected;
    return s.str();
  };
  if (max_iterations < 0) return bad("max_iterations", max_iterations, ">= 0");
  if (memory < 1) return bad("memory", memory, ">= 1");
  if (!(initial_step > 0.0) || !std::isfinite(initial_step))
    return bad("initial_step", initial_step, "a finite value > 0");
  if (!(scaling_decay >= 0.0 && scaling_decay < 1.0))
    return bad("scaling_decay", scaling_decay, "a value in [0, 1)");
  for (const auto& [field, value] :
       {std::pair<const char*, double>{"function_tolerance", function_tolerance},
        {"gradient_tolerance", gradient_tolerance},
        {"parameter_tolerance", parameter_tolerance}}) {
    if (!(value >= 0.0) || !std::isfinite(value)) return bad(field, value, "a finite value >= 0");
  }
  return {};
}

std::string LbfgsSummary::brief_report() const {
  std::ostringstream s;
  const char* why = termination == LbfgsTermination::kConverged           ? "converged"
                    : termination == LbfgsTermination::kMaxIterations     ? "max iterations"
                    : termination == LbfgsTermination::kNumericalFailure  ? "numerical failure"
                    : termination == LbfgsTermination::kLineSearchFailure ? "line search failure"
                                                                          : "stopped by callback";
  s << "L-BFGS: " << why << " after " << iterations << " steps (" << evaluations
    << " evaluations), cost " << initial_cost << " -> " << last_cost << " (" << total_seconds
    << " s)";
  if (!message.empty()) s << ": " << message;
  return s.str();
}

LbfgsSummary lbfgs_minimize(FirstOrderFunction& f, const LbfgsOptions& options,
                            std::vector<double>& x) {
  if (const std::string why = options.invalid_reason(); !why.empty())
    throw std::invalid_argument(why);
  const int n = f.num_parameters();
  if (static_cast<int>(x.size()) != n) {
    throw std::invalid_argument("lbfgs_minimize: x has " + std::to_string(x.size()) +
                                " entries, the function takes " + std::to_string(n));
  }
  const auto start = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  LbfgsSummary summary;
  auto finish = [&](LbfgsTermination why, std::string message = {}) {
    summary.termination = why;
    summary.message = std::move(message);
    summary.total_seconds = elapsed();
    return summary;
  };

  std::vector<double> g(n), d(n), trial(n), trial_g(n), lo_x(n), lo_g(n), s(n), y(n);
  double cost = 0.0;
  std::string error;
  summary.evaluations = 1;
  if (!evaluate_finite(f, x, &cost, g, &error))
    return finish(LbfgsTermination::kNumericalFailure, "evaluation 1: " + error);
  summary.initial_cost = summary.last_cost = cost;
  auto report = [&](int iteration) {
    if (!options.callback) return true;
    LbfgsIterationSummary it;
    it.iteration = iteration;
    it.evaluations = summary.evaluations;
    it.cost = cost;
    it.gradient_norm = std::sqrt(dot(g, g));
    it.elapsed_seconds = elapsed();
    it.x = x.data();
    return options.callback(it);
  };
  if (!report(0)) return finish(LbfgsTermination::kUserStop);

  CurvaturePairs pairs(options.memory, n);
  DiagonalScaling scaling(options, n);
  scaling.add(g);
  std::vector<double> hg(n);
  // Weak Wolfe conditions (Lewis and Overton 2013): sufficient decrease and g(t)'d >= c2 g'd.
  // Unlike the strong ones they hold just past a kink, where the slope jumps.
  constexpr double kDecrease = 1e-4, kCurvature = 0.9;
  constexpr int kMaxTrials = 40;
  for (int k = 1; k <= options.max_iterations; ++k) {
    const double g_max = max_abs(g);
    if (g_max <= options.gradient_tolerance)
      return finish(LbfgsTermination::kConverged, "gradient below tolerance");
    // Without curvature pairs: a step along -diag(h0) g whose largest move is initial_step.
    const std::vector<double>& h0 = scaling.h0();
    for (int j = 0; j < n; ++j) hg[j] = h0[j] * g[j];
    const double initial_gamma = options.initial_step / max_abs(hg);
    bool accepted = false;
    for (int attempt = 0; attempt < 2 && !accepted; ++attempt) {
      pairs.direction(g, h0, initial_gamma, d);
      double slope = dot(g, d);
      if (!(slope < 0.0)) {  // not a descent direction: forget the curvature
        pairs.clear();
        pairs.direction(g, h0, initial_gamma, d);
        slope = dot(g, d);
      }
      double lo = 0.0, hi = std::numeric_limits<double>::infinity(), t = 1.0, lo_cost = cost;
      for (int trial_index = 0; trial_index < kMaxTrials; ++trial_index) {
        for (int i = 0; i < n; ++i) trial[i] = x[i] + t * d[i];
        double trial_cost = 0.0;
        ++summary.evaluations;
        if (!evaluate_finite(f, trial, &trial_cost, trial_g, &error)) {
          summary.iterations = k - 1;
          return finish(LbfgsTermination::kNumericalFailure,
                        "evaluation " + std::to_string(summary.evaluations) + ": " + error);
        }
        if (trial_cost > cost + kDecrease * t * slope) {
          hi = t;
        } else if (dot(trial_g, d) < kCurvature * slope) {
          lo = t;
          lo_cost = trial_cost;
          lo_x.swap(trial);
          lo_g.swap(trial_g);
        } else {
          lo = t;
          lo_cost = trial_cost;
          lo_x.swap(trial);
          lo_g.swap(trial_g);
          accepted = true;
          break;
        }
        t = std::isfinite(hi) ? 0.5 * (lo + hi) : 2.0 * t;
      }
      // Sufficient decrease without the curvature condition still makes progress.
      if (!accepted && lo > 0.0) accepted = true;
      if (accepted) {
        for (int i = 0; i < n; ++i) {
          s[i] = lo_x[i] - x[i];
          y[i] = lo_g[i] - g[i];
        }
        pairs.push(s, y);
        const double previous = cost;
        x.swap(lo_x);
        g.swap(lo_g);
        scaling.add(g);
        cost = lo_cost;
        summary.iterations = k;
        summary.last_cost = cost;
        if (!report(k)) return finish(LbfgsTermination::kUserStop);
        if (previous - cost <= options.function_tolerance * std::abs(previous))
          return finish(LbfgsTermination::kConverged, "cost change below tolerance");
        const double step = std::sqrt(dot(s, s));
        if (step <=
            options.parameter_tolerance * (std::sqrt(dot(x, x)) + options.parameter_tolerance))
          return finish(LbfgsTermination::kConverged, "step below tolerance");
      } else if (pairs.size() == 0) {
        return finish(LbfgsTermination::kLineSearchFailure,
                      "no step along steepest descent decreased the cost");
      } else {
        pairs.clear();  // retry once along steepest descent
      }
    }
    if (!accepted)
      return finish(LbfgsTermination::kLineSearchFailure,
                    "no step along steepest descent decreased the cost");
  }
  return finish(LbfgsTermination::kMaxIterations);
}

}  // namespace motionopt
