// PARC's compute_approx_body_constraints: body constraints guessed from contact labels.
//
// For left_foot, right_foot, left_hand, right_hand (those the model has): frames with contact
// > 0.9 split into runs of consecutive frames; each run gives (first frame, last frame, point)
// where the point is the run's mean body position (feet: the centre of the foot's first geom,
// p + R * offset) projected onto the terrain surface. PARC projects with 1000 SGD steps on
// phi^2; we take the exact closest surface point (Embree, SurfaceProjector). PARC's quirk of
// dropping a final run that is a single frame is kept (options.drop_final_single_frame_run).
// Bodies whose first geom is a sphere or box keep exactly PARC's constraints; any other body
// gets the sole rule of ours below (sole points with their own targets).
#pragma once

#include <string>
#include <vector>

#include "geometry/terrain.h"
#include "kinematics/body_constraint.h"
#include "kinematics/motion.h"

namespace motionopt {

enum class ConstraintProjection {
  kClosestSurfacePoint,  // exact: Embree closest point on the terrain surface (default)
  kParcColumnSgd,        // PARC's SGD on its column SDF (parc_column_projection.h);
                         // needs a heightfield terrain
};

struct ApproxBodyConstraintOptions {
  ConstraintProjection projection = ConstraintProjection::kClosestSurfacePoint;
  double contact_threshold = 0.9;
  std::vector<std::string> feet{"left_foot", "right_foot"};
  std::vector<std::string> hands{"left_hand", "right_hand"};
  bool drop_final_single_frame_run = true;  // PARC
  // Ours: when the model has none of `feet` and `hands`, the MJCF's contact bodies
  // (custom contact_bodies text) are constrained instead.
  bool contact_bodies_when_unnamed = true;
  // Ours, the sole rule for bodies whose first geom is neither a sphere nor a box (needs
  // body_points, the body-local sample points the optimizer uses): at the run's mean pose,
  // the points within sole_height of the body's lowest point form its sole; each sole point's
  // mean world position over the run is projected onto the terrain (the same projection as
  // PARC's points), raised by the point's height h above the lowest sole point (so the sole
  // keeps its shape: its lowest points on the surface, a point h up on the side h above it),
  // and the point is held within sole_radius of that target. Without body_points such
  // bodies get PARC's point-only constraint, which no rule reads.
  const std::vector<std::vector<Vec3>>* body_points = nullptr;
  double sole_height = 0.02;
  double sole_radius = 0.02;
};

// Frame runs of `flags` (true frames), as PARC's extract_consecutive_trues groups them.
std::vector<std::pair<int, int>> contact_runs(const std::vector<bool>& flags,
                                              bool drop_final_single_frame_run);

// One list per body of the model (empty for bodies other than feet and hands). Contacts may
// be per body or per contact body (align_contacts_to_bodies).
BodyConstraints compute_approx_body_constraints(const MotionFrames& motion, const Model& char_model,
                                                const Terrain& terrain,
                                                const ApproxBodyConstraintOptions& options = {});

}  // namespace motionopt
