// Bounds on the signed distance of any bounded solid from its own SDF, sampled once on a
// coarse grid of nodes: phi being 1-Lipschitz, phi(x) lies within |x - n| of phi(n) for the
// node n nearest to x (clamped to the grid, so this holds everywhere), and outside the box
// holding the solid (and the half-spaces it may also fill) phi is at least the distance to
// them. For mesh terrains and any other kind without a bound of its own.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <vector>

#include "geometry/bound_node_grid.h"
#include "geometry/distance_bound.h"
#include "geometry/signed_distance.h"

namespace motionopt {

struct SampledDistanceBoundOptions {
  double spacing = 0.1;             // metres between nodes; grown to keep max_nodes
  std::size_t max_nodes = 1 << 20;  // 8 MB of doubles
  // Metres added to every bound: 0 for an exact SDF (1e-9 m covers rounding anyway); an
  // approximate backend's error otherwise (its values are then trusted within it).
  double slack = 0.0;
  // Half-spaces {x : n . x + offset <= 0} (n a unit vector, as (n, offset)) the solid may fill
  // beyond the box: an unbounded plane of a scene on the primitives backend.
  std::vector<Eigen::Vector4d> half_spaces;
  // The SDF's largest value (a grid clamped to its band): beyond the box it is at least the
  // smaller of this and the distance to the box.
  double ceiling = std::numeric_limits<double>::infinity();
};

class SampledDistanceBound : public DistanceBound {
 public:
  // Samples `sdf` (not kept) on nodes covering [solid_lo, solid_hi] grown by one spacing;
  // every point of the solid must lie in that box or in options.half_spaces. Throws std::invalid_argument for an empty
  // or non-finite box or bad options.
  SampledDistanceBound(const SignedDistance& sdf, const Eigen::Vector3d& solid_lo,
                       const Eigen::Vector3d& solid_hi,
                       const SampledDistanceBoundOptions& options = {});

  double ball_lower_bound(const Eigen::Vector3d& centre, double radius) const override;
  void point_bounds(const Eigen::Vector3d* x, int n, double* lower, double* upper) const override;
  // Reach does not tighten a sampled bound: the point bounds.
  void lower_bounds_within_reach(const Eigen::Vector3d& centre, double radius, double reach,
                                 const Eigen::Vector3d* x, int n, double* lower) const override;

  double spacing() const { return grid_.spacing; }
  std::size_t num_nodes() const { return phi_.size(); }
  std::size_t memory_bytes() const { return phi_.size() * sizeof(double); }

 private:
  // phi at the node nearest to x and the distance to it; false for a non-finite x.
  bool nearest(const Eigen::Vector3d& x, double* phi, double* distance) const;
  // Distance to the solid's box and half-spaces (0 within them).
  double outside_box(const Eigen::Vector3d& x) const;
  // Lower bound on phi over the ball (x, radius) from phi at a node d from x.
  double lower_bound_at(const Eigen::Vector3d& x, double phi, double d, double radius) const;

  Eigen::Vector3d solid_lo_, solid_hi_;
  std::vector<Eigen::Vector4d> half_spaces_;
  double slack_ = 0.0, ceiling_ = 0.0;
  BoundNodeGrid grid_;
  std::vector<double> phi_;  // at grid_.index(i, j, k)
};

}  // namespace motionopt
