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
  slack_ = options.slack + kRounding;
  spacing_ = options.spacing;
  const Eigen::Vector3d extent = solid_hi - solid_lo;
  auto count = [&](double e) { return static_cast<std::size_t>(std::ceil(e / spacing_)) + 3; };
  while (count(extent.x()) * count(extent.y()) * count(extent.z()) > options.max_nodes)
    spacing_ *= 1.25;
  inv_spacing_ = 1.0 / spacing_;
  origin_ = solid_lo - Eigen::Vector3d::Constant(spacing_);
  for (int a = 0; a < 3; ++a) n_[a] = static_cast<int>(count(extent[a]));
  phi_.resize(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2]);
  // One x-slab per task; the backend answers each slab as one batch.
  tbb::parallel_for(tbb::blocked_range<int>(0, n_[0], 1), [&](const tbb::blocked_range<int>& r) {
    std::vector<Eigen::Vector3d> nodes(static_cast<std::size_t>(n_[1]) * n_[2]);
    for (int i = r.begin(); i != r.end(); ++i) {
      for (int j = 0; j < n_[1]; ++j)
        for (int k = 0; k < n_[2]; ++k)
          nodes[static_cast<std::size_t>(j) * n_[2] + k] =
              origin_ + spacing_ * Eigen::Vector3d(i, j, k);
      sdf.query(nodes.data(), nodes.size(), &phi_[static_cast<std::size_t>(i) * nodes.size()],
                nullptr);
    }
  });
  for (double v : phi_)
    if (!std::isfinite(v))
      throw std::invalid_argument("SampledDistanceBound: the SDF (" + sdf.name() +
                                  ") is not finite at a grid node");
}

bool SampledDistanceBound::nearest(const Eigen::Vector3d& x, double* phi, double* distance) const {
  if (!x.allFinite()) return false;
  int index[3];
  Eigen::Vector3d node;
  for (int a = 0; a < 3; ++a) {
    // Clamped first, so truncating g + 0.5 rounds (inline, where std::round is a libm call);
    // any node gives a valid bound, the nearest the tightest.
    const double g = std::clamp((x[a] - origin_[a]) * inv_spacing_, 0.0,
                                static_cast<double>(n_[a] - 1));
    index[a] = std::min(static_cast<int>(g + 0.5), n_[a] - 1);
    node[a] = origin_[a] + spacing_ * index[a];
  }
  *phi = phi_[(static_cast<std::size_t>(index[0]) * n_[1] + index[1]) * n_[2] + index[2]];
  *distance = (x - node).norm();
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
  return std::max(phi - d - radius, box > 0.0 ? box : -kInf) - slack_;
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
