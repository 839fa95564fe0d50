// Pseudo-Huber robust kernel of PARC's sliding loss, on a squared norm s = |x|^2:
//   rho(s) = sqrt(s + k^2) - k,   drho/ds = 1 / (2 sqrt(s + k^2)).
// Quadratic (s / 2k) near 0, linear (|x|) far out; smooth everywhere for k > 0.
#pragma once

#include <cmath>

namespace motionopt {

inline constexpr double kSlidingHuberScale = 0.03;  // PARC's c

struct PseudoHuber {
  double value;
  double d_squared;  // drho/ds
};

inline PseudoHuber pseudo_huber(double squared_norm, double k) {
  const double r = std::sqrt(squared_norm + k * k);
  return {r - k, 0.5 / r};
}

}  // namespace motionopt
