// A differentiable scalar function of a flat parameter vector (Ceres' FirstOrderFunction).
#pragma once

#include <string>

namespace motionopt {

class FirstOrderFunction {
 public:
  virtual ~FirstOrderFunction() = default;
  virtual int num_parameters() const = 0;
  // cost = f(x); gradient (num_parameters doubles) = df/dx when not null. Returns false on a
  // numerical failure, with a readable reason in `error`.
  virtual bool evaluate(const double* x, double* cost, double* gradient, std::string* error) = 0;
};

}  // namespace motionopt
