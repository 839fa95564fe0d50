#include "geometry/sampled_distance_bound.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace motionopt {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kRounding = 1e-9;  // metres; far above the rounding of distances and norms

}  // namespace

SampledDistanceBound::SampledDistanceBound(const SignedDistance& sdf,
                                           const Eigen::Vector3d& solid_lo,
                                           const Eigen::Vector3d& solid_hi,
                                           const SampledDistanceBoundOptions& options)
    : solid_lo_(solid_lo), solid_hi_(solid_hi), half_spaces_(options.half_spaces) {
  if (!(solid_lo.allFinite() && solid_hi.allFinite() &&
        (solid_lo.array() <= solid_hi.array()).all()))
    throw std::invalid_argument(
        "SampledDistanceBound: the solid's box must be finite and not empty");
  if (!(options.spacing > 0.0) || !std::isfinite(options.spacing) || options.max_nodes < 8 ||
      !(options.slack >= 0.0) || !std::isfinite(options.slack))
    throw std::invalid_argument(
        "SampledDistanceBound: expected spacing > 0, max_nodes >= 8 and slack >= 0, got " +
        std::to_string(options.spacing) + ", " + std::to_string(options.max_nodes) + ", " +
        std::to_string(options.slack));
  for (const Eigen::Vector4d& h : half_spaces_)
    if (!h.allFinite() || std::abs(h.head<3>().norm() - 1.0) > 1e-9)
      throw std::invalid_argument(
          "SampledDistanceBound: a half-space needs a finite unit normal and offset");
  if (!(options.ceiling > 0.0))
    throw std::invalid_argument("SampledDistanceBound: expected a ceiling > 0, got " +
                                std::to_string(options.ceiling));
  slack_ = options.slack + kRounding;
  ceiling_ = options.ceiling;
  grid_ = BoundNodeGrid(solid_lo, solid_hi, options.spacing, options.max_nodes);
  phi_.resize(grid_.size());
  // One x-slab per task; the backend answers each slab as one batch.
  const int nx = grid_.n[0], ny = grid_.n[1], nz = grid_.n[2];
  tbb::parallel_for(tbb::blocked_range<int>(0, nx, 1), [&](const tbb::blocked_range<int>& r) {
    std::vector<Eigen::Vector3d> nodes(static_cast<std::size_t>(ny) * nz);
    for (int i = r.begin(); i != r.end(); ++i) {
      for (int j = 0; j < ny; ++j)
        for (int k = 0; k < nz; ++k) nodes[static_cast<std::size_t>(j) * nz + k] = grid_.node(i, j, k);
      sdf.query(nodes.data(), nodes.size(), &phi_[grid_.index(i, 0, 0)], nullptr);
    }
  });
  for (double v : phi_)
    if (!std::isfinite(v))
      throw std::invalid_argument("SampledDistanceBound: the SDF (" + sdf.name() +
                                  ") is not finite at a grid node");
}

bool SampledDistanceBound::nearest(const Eigen::Vector3d& x, double* phi, double* distance) const {
  std::size_t node = 0;
  if (!grid_.nearest(x, &node, distance)) return false;
  *phi = phi_[node];
  return true;
}

double SampledDistanceBound::outside_box(const Eigen::Vector3d& x) const {
  const Eigen::Vector3d gap =
      (solid_lo_ - x).cwiseMax(x - solid_hi_).cwiseMax(Eigen::Vector3d::Zero());
  double distance = gap.norm();
  for (const Eigen::Vector4d& h : half_spaces_)
    distance = std::min(distance, std::max(0.0, h.head<3>().dot(x) + h[3]));
  return distance;
}

// Outside the solid's box and half-spaces phi is at least the distance to them (which is 0
// inside them, where phi may be negative: there only the sampled bound holds).
double SampledDistanceBound::lower_bound_at(const Eigen::Vector3d& x, double phi, double d,
                                            double radius) const {
  const double box = outside_box(x) - radius;
  return std::max(phi - d - radius, box > 0.0 ? std::min(box, ceiling_) : -kInf) - slack_;
}

double SampledDistanceBound::ball_lower_bound(const Eigen::Vector3d& c, double r) const {
  double phi = 0.0, d = 0.0;
  if (!std::isfinite(r) || !nearest(c, &phi, &d)) return -kInf;
  return lower_bound_at(c, phi, d, r);
}

void SampledDistanceBound::point_bounds(const Eigen::Vector3d* x, int n, double* lower,
                                        double* upper) const {
  for (int k = 0; k < n; ++k) {
    double phi = 0.0, d = 0.0;
    if (!nearest(x[k], &phi, &d)) {
      lower[k] = -kInf;
      upper[k] = kInf;
      continue;
    }
    lower[k] = lower_bound_at(x[k], phi, d, 0.0);
    upper[k] = phi + d + slack_;
  }
}

void SampledDistanceBound::lower_bounds_within_reach(const Eigen::Vector3d&, double, double,
                                                     const Eigen::Vector3d* x, int n,
                                                     double* lower) const {
  for (int k = 0; k < n; ++k) {
    double phi = 0.0, d = 0.0;
    lower[k] = nearest(x[k], &phi, &d) ? lower_bound_at(x[k], phi, d, 0.0) : -kInf;
  }
}

}  // namespace motionopt
