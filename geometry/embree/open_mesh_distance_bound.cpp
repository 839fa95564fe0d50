#include "geometry/embree/open_mesh_distance_bound.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "geometry/embree/embree_mesh_query.h"

namespace motionopt {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;
// The hierarchical winding number is trusted within this (measured ~1e-4 off the surface);
// it is allowed once at the node and once at the point.
constexpr double kWindingError = 0.005;
// Widest interval of w carried down a column before w is evaluated again.
constexpr double kWindingSpread = 0.03;
constexpr std::size_t kGroupSize = 32;

using Segment = std::array<Eigen::Vector3d, 2>;

double segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                        const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0.0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// To the vertical ray from a down to z = -infinity.
double down_ray_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a) {
  return p.z() >= a.z() ? (p - a).norm() : (p - a).head<2>().norm();
}

// To the curtain below segment (a, b): the planar region {a + t (b - a) - s z : t in [0, 1],
// s >= 0}. Inside its plane's projection it is the distance to the plane, else to its
// boundary (the segment and the two rays).
double curtain_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                        const Eigen::Vector3d& b) {
  const Eigen::Vector2d h = (b - a).head<2>();
  const double length2 = h.squaredNorm();
  if (!(length2 > 0.0)) return down_ray_distance(p, a.z() >= b.z() ? a : b);
  const Eigen::Vector2d along = (p - a).head<2>();
  const double t = along.dot(h) / length2;
  double best =
      std::min({segment_distance(p, a, b), down_ray_distance(p, a), down_ray_distance(p, b)});
  if (t >= 0.0 && t <= 1.0 && p.z() <= a.z() + t * (b.z() - a.z()))
    best = std::min(best, std::abs(along.x() * h.y() - along.y() * h.x()) / std::sqrt(length2));
  return best;
}

double box_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& lo,
                    const Eigen::Vector3d& hi) {
  return (lo - p).cwiseMax(p - hi).cwiseMax(Eigen::Vector3d::Zero()).norm();
}

// Segments in groups of kGroupSize with their boxes, for nearest-distance queries that skip
// groups whose box is already farther than the best so far.
class SegmentGroups {
 public:
  // below: each segment also stands for the curtain under it (boxes reach z = -infinity).
  SegmentGroups(std::vector<Segment> segments, bool below) : segments_(std::move(segments)) {
    std::sort(segments_.begin(), segments_.end(), [](const Segment& s, const Segment& t) {
      const Eigen::Vector3d ms = s[0] + s[1], mt = t[0] + t[1];
      return std::lexicographical_compare(ms.data(), ms.data() + 3, mt.data(), mt.data() + 3);
    });
    for (std::size_t begin = 0; begin < segments_.size(); begin += kGroupSize) {
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(kInf), hi = -lo;
      for (std::size_t k = begin; k < std::min(begin + kGroupSize, segments_.size()); ++k)
        for (const Eigen::Vector3d& v : segments_[k]) {
          lo = lo.cwiseMin(v);
          hi = hi.cwiseMax(v);
        }
      if (below) lo.z() = -kInf;
      boxes_.push_back({lo, hi});
    }
  }

  template <class Distance>
  double nearest(const Eigen::Vector3d& p, const Distance& distance) const {
    double best = kInf;
    for (std::size_t g = 0; g < boxes_.size(); ++g) {
      if (box_distance(p, boxes_[g][0], boxes_[g][1]) >= best) continue;
      const std::size_t end = std::min((g + 1) * kGroupSize, segments_.size());
      for (std::size_t k = g * kGroupSize; k < end; ++k)
        best = std::min(best, distance(p, segments_[k][0], segments_[k][1]));
    }
    return best;
  }

 private:
  std::vector<Segment> segments_;
  std::vector<std::array<Eigen::Vector3d, 2>> boxes_;
};

// Bound on |w(x) - w(n)| for |x - n| <= rho, the ball clear of faces and curtains and at
// distance r > rho from every open rim edge: the integral of the gradient bound (below).
double winding_change(double r, double rho, double length, double edges) {
  const double by_length = length / (4.0 * kPi) * rho / (r * (r - rho));
  const double by_count = edges / 4.0 * std::log(r / (r - rho));
  return std::min(by_length, by_count);
}

// The largest radius rho around a node at distance r from every open rim edge over which w
// (below 0.5 by `margin` at the node) cannot reach 0.5: the integral of the gradient bound
// along a segment from the node, A rho / (r (r - rho)) with A = L / (4 pi), or
// (E / 4) ln(r / (r - rho)), stays below the margin (L: the edges' total length, E: their
// count; the first from |e| / r^2 per edge, the second from pi / r).
double winding_radius(double r, double margin, double length, double edges) {
  if (!(r > 0.0)) return 0.0;
  const double a = length / (4.0 * kPi);
  const double by_length = margin * r * r / (a + margin * r);
  const double by_count = r * -std::expm1(-margin / (edges / 4.0));
  return std::max(by_length, by_count);
}

}  // namespace

OpenMeshDistanceBound::OpenMeshDistanceBound(const SolidMesh& solid,
                                             const OpenMeshDistanceBoundOptions& options) {
  if (solid.surface.triangles.empty() || !solid.winding)
    throw std::invalid_argument("OpenMeshDistanceBound: the solid has no surface");
  if (!(options.spacing > 0.0) || !std::isfinite(options.spacing) || options.max_nodes < 8 ||
      !(options.margin >= 0.0) || !std::isfinite(options.margin))
    throw std::invalid_argument(
        "OpenMeshDistanceBound: expected spacing > 0, max_nodes >= 8 and margin >= 0, got " +
        std::to_string(options.spacing) + ", " + std::to_string(options.max_nodes) + ", " +
        std::to_string(options.margin));
  const TriangleMesh& all = solid.oriented;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(kInf), hi = -lo;
  for (const Eigen::Vector3i& t : all.triangles)
    for (int k = 0; k < 3; ++k) {
      lo = lo.cwiseMin(all.vertices[t[k]]);
      hi = hi.cwiseMax(all.vertices[t[k]]);
    }
  // Embree finds the closest triangle in float and refines it in double: a near-tie may go
  // to a triangle a float rounding farther.
  slack_ = 1e-9 + 1e-6 * (hi - lo).norm();
  grid_ = BoundNodeGrid(lo.array() - options.margin, hi.array() + options.margin, options.spacing,
                        options.max_nodes);
  const EmbreeMeshQuery surface(solid.surface);
  // Faces off the surface (dropped, or cut into pieces) change w too; where there are none,
  // the surface's distance is the faces'.
  const bool all_on_surface = solid.report.dropped_triangles == 0 &&
                              solid.report.split_triangles == 0 &&
                              solid.surface.triangles.size() == all.triangles.size();
  const std::unique_ptr<EmbreeMeshQuery> off_surface =
      all_on_surface ? nullptr : std::make_unique<EmbreeMeshQuery>(all);
  const SegmentGroups curtains(solid.curtained_rim, true), open(solid.open_rim, false);
  double open_length = 0.0;
  for (const Segment& e : solid.open_rim) open_length += (e[1] - e[0]).norm();
  const double open_edges = static_cast<double>(solid.open_rim.size());
  distance_.resize(grid_.size());
  outside_.assign(grid_.size(), 0.0);
  // Down each column of nodes, w is known within [low, high] from the node above where the
  // step between them meets no face or curtain (it changes by at most the gradient bound's
  // integral there, by nothing without open rim edges) and evaluated afresh elsewhere, or
  // where the interval has grown too wide to prove anything.
  const double spacing = grid_.spacing;
  tbb::parallel_for(
      tbb::blocked_range<int>(0, grid_.n[0], 1), [&](const tbb::blocked_range<int>& r) {
        for (int i = r.begin(); i != r.end(); ++i)
          for (int j = 0; j < grid_.n[1]; ++j) {
            double low = 0.0, high = 0.0;
            bool known = false;  // [low, high] holds w here, from the node above
            for (int k = grid_.n[2] - 1; k >= 0; --k) {
              const std::size_t node = grid_.index(i, j, k);
              const Eigen::Vector3d p = grid_.node(i, j, k);
              distance_[node] = std::sqrt(surface.closest_point(p).squared_distance);
              const double to_faces =
                  off_surface ? std::sqrt(off_surface->closest_point(p).squared_distance)
                              : distance_[node];
              const double clear =
                  std::min(to_faces - slack_, curtains.nearest(p, curtain_distance));
              const double rim = open_edges > 0 ? open.nearest(p, segment_distance) : kInf;
              if (!(known && (low >= 0.5 || high - low <= kWindingSpread))) {
                const double w = (*solid.winding)(p);
                low = w - kWindingError;
                high = w + kWindingError;
              }
              double radius = 0.0;
              const double margin = 0.5 - high - kWindingError;
              if (margin > 0.0) {
                radius = clear;
                if (open_edges > 0)
                  radius = std::min(radius, winding_radius(rim, margin, open_length, open_edges));
              }
              outside_[node] = radius > 0.0 ? radius * (1.0 - 1e-9) : 0.0;
              // To the node below: a step of one spacing, clear of faces and curtains.
              known = clear > spacing && rim > spacing;
              if (known && open_edges > 0) {
                const double change = winding_change(rim, spacing, open_length, open_edges);
                low -= change;
                high += change;
              }
            }
          }
      });
  for (double d : distance_)
    if (!std::isfinite(d))
      throw std::invalid_argument("OpenMeshDistanceBound: no surface triangle near a grid node (" +
                                  solid.surface.source + ")");
}

std::size_t OpenMeshDistanceBound::proven_outside_nodes() const {
  return static_cast<std::size_t>(
      std::count_if(outside_.begin(), outside_.end(), [](double r) { return r > 0.0; }));
}

double OpenMeshDistanceBound::lower_bound(const Eigen::Vector3d& x, double radius,
                                          double* upper) const {
  std::size_t node = 0;
  double to_node = 0.0;
  if (!std::isfinite(radius) || !grid_.nearest(x, &node, &to_node)) {
    if (upper) *upper = kInf;
    return -kInf;
  }
  const double d = distance_[node], reach = to_node + radius;
  if (upper) *upper = d + reach + slack_;
  return (reach < outside_[node] ? d - reach : -(d + reach)) - slack_;
}

double OpenMeshDistanceBound::ball_lower_bound(const Eigen::Vector3d& centre, double radius) const {
  return lower_bound(centre, radius, nullptr);
}

void OpenMeshDistanceBound::point_bounds(const Eigen::Vector3d* x, int n, double* lower,
                                         double* upper) const {
  for (int k = 0; k < n; ++k) lower[k] = lower_bound(x[k], 0.0, &upper[k]);
}

void OpenMeshDistanceBound::lower_bounds_within_reach(const Eigen::Vector3d&, double, double,
                                                      const Eigen::Vector3d* x, int n,
                                                      double* lower) const {
  for (int k = 0; k < n; ++k) lower[k] = lower_bound(x[k], 0.0, nullptr);
}

}  // namespace motionopt
