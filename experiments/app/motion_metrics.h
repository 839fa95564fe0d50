// Plain-metre measures of the defects the optimizer removes, for summaries and the quick
// start table (the loss terms are sums with PARC's units; these say how far, in metres).
#pragma once

#include <nlohmann/json.hpp>

#include "geometry/signed_distance.h"
#include "kinematics/motion.h"
#include "optim/body_point_layout.h"

namespace motionopt {

struct ContactMetrics {
  double max_penetration_m = 0.0;   // deepest sample point below the surface, any frame
  double mean_penetration_m = 0.0;  // per frame the deepest point, averaged over frames
  double foot_sliding_m = 0.0;      // horizontal travel of foot bodies while in contact
                                    // (contact > 0.5 at both ends of a step), both feet
  double contact_distance_m = 0.0;  // mean over labelled contacts (> 0.5) of the gap between
                                    // the body's closest point and the surface (0 touching)
  int contact_frames = 0;           // labelled (frame, body) contacts counted above
};

// Foot bodies are those whose name contains "foot" (all contact-labelled bodies when none).
ContactMetrics contact_metrics(const Model& model, const MotionFrames& motion,
                               const BodyPoints& body_points, const SignedDistance& terrain);

nlohmann::json to_json(const ContactMetrics& metrics);

}  // namespace motionopt
