// PARC's way of putting a constraint point on a heightfield (compute_approx_body_constraints'
// optimize_contact_points): 1000 SGD steps, lr 0.01, on phi_c(x)^2 where phi_c is PARC's
// non-inverted points_hf_sdf: the union of the box columns [cell] x [min(hf) - 10, h_ij]
// taken as min over boxes of the box SDF. Outside the solid that is the exact distance;
// inside, it is the distance to the point's OWN column's boundary, side faces included, so a
// point below the ground near a column side lands on that internal side face, not on the
// surface. Kept only to reproduce PARC (ApproxBodyConstraintOptions::projection).
#pragma once

#include "geometry/heightfield.h"
#include "kinematics/rotation.h"

namespace motionopt {

// PARC's column-union SDF and its gradient (PyTorch's subgradient of its box SDF).
double parc_column_sdf(const Heightfield& hf, const Vec3& p, Vec3* gradient);

Vec3 parc_project_point(const Heightfield& hf, const Vec3& p, int steps = 1000,
                        double learning_rate = 0.01);

}  // namespace motionopt
