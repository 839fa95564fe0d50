// Plain-metre measures of the defects the optimizer removes, for summaries and the quick
// start table (the loss terms are sums with PARC's units; these say how far, in metres).
// README ("Skating metrics") gives the formulas.
#pragma once

#include <nlohmann/json.hpp>

#include "geometry/signed_distance.h"
#include "kinematics/motion.h"
#include "optim/body_point_layout.h"

namespace motionopt {

inline constexpr double kSkateContactHeight = 0.05;    // m: a point this close is in contact
inline constexpr double kSkateStepThreshold = 0.0025;  // m per frame: more is a skating step

// Foot skating over consecutive frame pairs (t, t+1) of contact bodies.
struct SkateMetrics {
  double distance_m = 0.0;         // sum over pairs of the mean horizontal step of contact points
  double max_speed_m_per_s = 0.0;  // the largest such step, times fps
  double ratio = 0.0;              // share of pairs where a near point steps > 2.5 mm
  int pairs = 0;                   // (frame pair, body) pairs counted
};

struct ContactMetrics {
  double max_penetration_m = 0.0;   // deepest sample point below the surface, any frame
  double mean_penetration_m = 0.0;  // per frame the deepest point, averaged over frames
  double foot_sliding_m = 0.0;      // horizontal travel of foot bodies while in contact
                                    // (contact > 0.5 at both ends of a step), both feet
  double contact_distance_m = 0.0;  // mean over labelled contacts (> 0.5) of the gap between
                                    // the body's closest point and the surface (0 touching)
  int contact_frames = 0;           // labelled (frame, body) contacts counted above
  SkateMetrics skate;               // pairs labelled in contact (> 0.5) at both frames, any body
  SkateMetrics height_skate;  // pairs of contact bodies with a point within 5 cm at both frames
};

// Foot bodies are those whose name contains "foot" (all contact-labelled bodies when none).
// Contact bodies for height_skate: the MJCF's contact bodies when it names them, else the
// bodies whose name contains "foot" or "hand" (all bodies when none does).
ContactMetrics contact_metrics(const Model& model, const MotionFrames& motion,
                               const BodyPoints& body_points, const SignedDistance& terrain);

// Per frame pair and foot body: the horizontal step of the body's contact points (as in
// SkateMetrics), m per frame; T-1 rows, one column per foot (names in `feet`).
std::vector<std::vector<double>> foot_steps(const Model& model, const MotionFrames& motion,
                                            const BodyPoints& body_points,
                                            const SignedDistance& terrain,
                                            std::vector<std::string>* feet = nullptr);

// The largest difference between two motions' per-frame foot steps, m: over foot bodies b and
// frames t, max |(p_{t+1,b} - p_tb) - (q_{t+1,b} - q_tb)|, p of `motion`, q of `reference`
// (over the frames both have). Against the result of steady labels, a pop that flickering
// labels cause shows as a jump of centimetres.
double max_foot_jump_m(const Model& model, const MotionFrames& motion,
                       const MotionFrames& reference);

nlohmann::json to_json(const ContactMetrics& metrics);
nlohmann::json to_json(const SkateMetrics& metrics);

}  // namespace motionopt
