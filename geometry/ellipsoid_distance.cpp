#include "geometry/ellipsoid_distance.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace motionopt {
namespace {

// Halvings of an interval of doubles before its ends are adjacent, with room to spare.
constexpr int kMaxBisections = 1100;

double robust_length(double a, double b, double c = 0.0) {
  const double m = std::max({std::abs(a), std::abs(b), std::abs(c)});
  if (m == 0.0) return 0.0;
  a /= m;
  b /= m;
  c /= m;
  return m * std::sqrt(a * a + b * b + c * c);
}

// Root s of sum_i (n_i / (s + r_i))^2 - 1 (r_last = 1) bracketed in [s0, s1].
template <int N>
double bisect_root(const std::array<double, N>& r, const std::array<double, N>& n, double s0,
                   double s1) {
  double s = s0;
  for (int i = 0; i < kMaxBisections; ++i) {
    s = 0.5 * (s0 + s1);
    if (s == s0 || s == s1) break;
    double g = -1.0;
    for (int k = 0; k < N; ++k) {
      const double ratio = n[k] / (s + r[k]);
      g += ratio * ratio;
    }
    if (g > 0.0) {
      s0 = s;
    } else if (g < 0.0) {
      s1 = s;
    } else {
      break;
    }
  }
  return s;
}

// Closest point on the ellipse (x/e0)^2 + (y/e1)^2 = 1, e0 >= e1, to y0, y1 >= 0.
Eigen::Vector2d closest_on_ellipse(double e0, double e1, double y0, double y1) {
  if (y1 > 0.0) {
    if (y0 > 0.0) {
      const double z0 = y0 / e0, z1 = y1 / e1, g = z0 * z0 + z1 * z1 - 1.0;
      if (g == 0.0) return {y0, y1};
      const double r0 = (e0 / e1) * (e0 / e1);
      const double s1 = g < 0.0 ? 0.0 : robust_length(r0 * z0, z1) - 1.0;
      const double s = bisect_root<2>({r0, 1.0}, {r0 * z0, z1}, z1 - 1.0, s1);
      return {r0 * y0 / (s + r0), y1 / (s + 1.0)};
    }
    return {0.0, e1};
  }
  const double numer0 = e0 * y0, denom0 = e0 * e0 - e1 * e1;
  if (numer0 < denom0) {
    const double xde0 = numer0 / denom0;
    return {e0 * xde0, e1 * std::sqrt(std::max(0.0, 1.0 - xde0 * xde0))};
  }
  return {e0, 0.0};
}

// Closest point on the ellipsoid with e0 >= e1 >= e2 to y (all coordinates >= 0).
Eigen::Vector3d closest_on_sorted_ellipsoid(const Eigen::Vector3d& e, const Eigen::Vector3d& y) {
  if (y[2] > 0.0) {
    if (y[1] > 0.0) {
      if (y[0] > 0.0) {
        const Eigen::Vector3d z = y.cwiseQuotient(e);
        const double g = z.squaredNorm() - 1.0;
        if (g == 0.0) return y;
        const double r0 = (e[0] / e[2]) * (e[0] / e[2]), r1 = (e[1] / e[2]) * (e[1] / e[2]);
        const double s1 = g < 0.0 ? 0.0 : robust_length(r0 * z[0], r1 * z[1], z[2]) - 1.0;
        const double s =
            bisect_root<3>({r0, r1, 1.0}, {r0 * z[0], r1 * z[1], z[2]}, z[2] - 1.0, s1);
        return {r0 * y[0] / (s + r0), r1 * y[1] / (s + r1), y[2] / (s + 1.0)};
      }
      const Eigen::Vector2d x = closest_on_ellipse(e[1], e[2], y[1], y[2]);
      return {0.0, x[0], x[1]};
    }
    if (y[0] > 0.0) {
      const Eigen::Vector2d x = closest_on_ellipse(e[0], e[2], y[0], y[2]);
      return {x[0], 0.0, x[1]};
    }
    return {0.0, 0.0, e[2]};
  }
  // y2 == 0: an inner point may have its closest point off this plane.
  const double denom0 = e[0] * e[0] - e[2] * e[2], denom1 = e[1] * e[1] - e[2] * e[2];
  const double numer0 = e[0] * y[0], numer1 = e[1] * y[1];
  if (numer0 < denom0 && numer1 < denom1) {
    const double xde0 = numer0 / denom0, xde1 = numer1 / denom1;
    const double discr = 1.0 - xde0 * xde0 - xde1 * xde1;
    if (discr > 0.0) return {e[0] * xde0, e[1] * xde1, e[2] * std::sqrt(discr)};
  }
  const Eigen::Vector2d x = closest_on_ellipse(e[0], e[1], y[0], y[1]);
  return {x[0], x[1], 0.0};
}

}  // namespace

double ellipsoid_signed_distance(const Eigen::Vector3d& radii, const Eigen::Vector3d& p,
                                 Eigen::Vector3d* gradient) {
  // Radii sorted largest first (stable, so equal radii keep their order: deterministic).
  std::array<int, 3> order{0, 1, 2};
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return radii[a] > radii[b]; });
  Eigen::Vector3d e, y;
  for (int k = 0; k < 3; ++k) {
    e[k] = radii[order[k]];
    y[k] = std::abs(p[order[k]]);
  }
  const Eigen::Vector3d x_sorted = closest_on_sorted_ellipsoid(e, y);
  Eigen::Vector3d x;
  for (int k = 0; k < 3; ++k) x[order[k]] = std::copysign(x_sorted[k], p[order[k]]);
  const bool inside = p.cwiseQuotient(radii).squaredNorm() < 1.0;
  const Eigen::Vector3d offset = p - x;
  const double distance = offset.norm();
  if (gradient) {
    if (distance > 1e-12 * radii.maxCoeff()) {
      *gradient = (inside ? -offset : offset) / distance;
    } else {  // on the surface: the normal there
      *gradient = p.cwiseQuotient(radii.cwiseProduct(radii)).normalized();
    }
  }
  return inside ? -distance : distance;
}

}  // namespace motionopt
