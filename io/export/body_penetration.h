// How deep each body sinks into the terrain, frame by frame (for the viewer and reports):
// the deepest of the body's sample points, max(0, -phi), phi the terrain's signed distance.
#pragma once

#include <vector>

#include "geometry/primitive_sampling.h"
#include "geometry/signed_distance.h"
#include "kinematics/forward_kinematics.h"
#include "kinematics/model.h"

namespace motionopt {

// #T * B depths in metres (>= 0), index t * B + b, for FK output `states`; the body points
// are geometry's sample_body_points(model, options), the ones the optimizer uses.
std::vector<double> body_penetration_depths(const Model& model, const BodyStates& states,
                                            const SignedDistance& sdf,
                                            const PointSamplingOptions& options);

}  // namespace motionopt
