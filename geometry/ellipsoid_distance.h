// Exact distance from a point to an axis-aligned ellipsoid (no closed form exists).
//
// Method (D. Eberly, "Distance from a Point to an Ellipse, an Ellipsoid, or a
// Hyperellipsoid", 2013): by symmetry work in the first octant with the radii sorted
// e0 >= e1 >= e2. The closest point x of a point y satisfies x_i = e_i^2 y_i / (t + e_i^2)
// for the one root t of F(t) = sum_i (e_i y_i / (t + e_i^2))^2 - 1 with t > -e2^2, and F is
// strictly decreasing there, so the root is bracketed and found by bisection down to
// adjacent doubles (at most ~1100 halvings, in practice ~60). A zero coordinate reduces the
// problem to the ellipse in the remaining plane, except for inner points on the plane
// y2 = 0 whose closest point lies off it (given in closed form). The same root covers inner
// points (t < 0), so the depth is exact as well.
#pragma once

#include <Eigen/Core>

namespace motionopt {

// Signed distance (negative inside) of `p` to the ellipsoid sum (p_i / radii_i)^2 = 1,
// radii > 0, and its gradient (unit; the outward normal at the closest point, or at p on
// the surface) when `gradient` is not null.
double ellipsoid_signed_distance(const Eigen::Vector3d& radii, const Eigen::Vector3d& p,
                                 Eigen::Vector3d* gradient);

}  // namespace motionopt
