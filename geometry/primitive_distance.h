// Exact signed distance of one analytic solid: plane, box, sphere, capsule, cylinder,
// ellipsoid (geometry/ellipsoid_distance.h). Exact inside too: the depth is the distance to
// the solid's own surface.
#pragma once

#include <Eigen/Core>

#include "geometry/solid.h"

namespace motionopt {

// True for the types solid_signed_distance answers (not mesh, not hfield).
bool is_analytic(SolidType type);

// Signed distance (negative inside) of the world point `p` to `solid`, and its world
// gradient (unit) when `gradient` is not null. Where the gradient is not unique (medial
// points, an axis), one of the valid directions is returned, always the same for the same
// point. Unbounded plane: the height above it. Bounded plane: the box of its rectangle,
// kPlaneSolidDepth deep. Requires is_analytic(solid.type).
double solid_signed_distance(const Solid& solid, const Eigen::Vector3d& p,
                             Eigen::Vector3d* gradient);

// A sphere (centre, radius) holding the solid; radius infinite for an unbounded plane.
void solid_bounding_sphere(const Solid& solid, Eigen::Vector3d& centre, double& radius);

// The smallest world axis-aligned box holding the solid (lo, hi); infinite for an unbounded
// plane. Requires is_analytic(solid.type).
void solid_world_box(const Solid& solid, Eigen::Vector3d& lo, Eigen::Vector3d& hi);

}  // namespace motionopt
