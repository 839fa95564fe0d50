// max(0, x) with its kink rounded off over [0, mu] (mu in metres, as the x it is applied to):
//   s(x) = 0 for x <= 0,  x^2 / (2 mu) on [0, mu],  x - mu / 2 beyond,
// continuously differentiable, at most mu / 2 below max(0, x) and equal to it (0) wherever
// x <= 0, so that the points culling proves outside (PENETRATION) or clear of the minimum
// (CONTACT) still add exactly nothing. L-BFGS's curvature model holds across the rounded kink
// (optim/lbfgs.h says why that matters). mu = 0: the exact hinge, with PyTorch's slope 1 at
// x = 0 as the terms have it (SPEC).
#pragma once

#include <cmath>

namespace motionopt {

struct SoftHinge {
  double value;
  double slope;
};

inline SoftHinge soft_hinge(double x, double mu) {
  if (!(mu > 0.0)) return {x > 0.0 ? x : 0.0, x >= 0.0 ? 1.0 : 0.0};
  if (std::isnan(x)) return {x, x};  // a NaN distance reaches the loss, as in the exact terms
  if (x <= 0.0) return {0.0, 0.0};
  if (x < mu) return {0.5 * x * x / mu, x / mu};
  return {x - 0.5 * mu, 1.0};
}

}  // namespace motionopt
