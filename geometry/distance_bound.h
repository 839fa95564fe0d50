// Conservative bounds on a terrain's signed distance phi (negative inside the solid), far
// cheaper than an exact query. The optimizer's evaluator asks them which points no loss term
// can read and sends only the others to the SignedDistance; it never learns the terrain's
// kind. Every bound holds for the terrain's exact SDF (an approximate backend over the same
// terrain is trusted to agree about them). Implementations: HeightfieldDistanceBound (PARC's
// columns), SampledDistanceBound (any bounded solid with 1-Lipschitz values, from its own SDF
// on a coarse grid) and OpenMeshDistanceBound (open meshes, whose sign changes off the faces:
// geometry/embree/open_mesh_distance_bound.h).
// A new terrain kind brings its bound here and attaches it to its SignedDistance
// (SignedDistance::set_distance_bound); nothing outside geometry/ changes.
// Thread-safe: every call is const and may run concurrently. Points are world coordinates.
#pragma once

#include <Eigen/Core>

namespace motionopt {

class DistanceBound {
 public:
  virtual ~DistanceBound() = default;
  // A lower bound on phi over the ball |y - centre| <= radius; -inf when nothing is known.
  // A value > 0 says no point of the ball is inside or on the terrain.
  virtual double ball_lower_bound(const Eigen::Vector3d& centre, double radius) const = 0;
  // lower[k] <= phi(x[k]) <= upper[k] for k < n (-inf / +inf where nothing is known; a
  // non-finite point gets both). lower > 0: surely outside; upper <= 0: surely not outside.
  virtual void point_bounds(const Eigen::Vector3d* x, int n, double* lower,
                            double* upper) const = 0;
  // For points x[k] within `radius` of `centre` and a finite reach >= 0: lower[k] such that
  // phi(x[k]) <= reach implies phi(x[k]) >= lower[k]; so lower[k] > reach proves
  // phi(x[k]) > reach. Looking only within reach makes this tighter than point_bounds.
  virtual void lower_bounds_within_reach(const Eigen::Vector3d& centre, double radius, double reach,
                                         const Eigen::Vector3d* x, int n, double* lower) const = 0;
};

}  // namespace motionopt
