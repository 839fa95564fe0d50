// Characters, motions and per-frame measurements shared by the motion experiments.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "geometry/heightfield.h"
#include "geometry/signed_distance.h"
#include "kinematics/body_constraint.h"
#include "kinematics/model.h"
#include "kinematics/motion.h"
#include "optim/body_point_layout.h"
#include "optim/loss_weights.h"
#include "optim/motion_problem.h"

namespace motionopt::experiments {

// A PARC case folder (<shared>/parc/cases/<name>/ layout, read from its JSON files).
struct ParcCase {
  std::string name, dir;
  MotionFrames input, parc_opt;
  Heightfield heightfield;
  BodyPoints body_points;
  BodyConstraints constraints;
  LossWeights weights;
  int num_iters = 0;
  double step_size = 0.0;
  nlohmann::json reference;  // reference.json
};
// Read with io's JSON motion, body point and constraint readers (for `model`) and the
// config loader of experiments/app (weights.yaml).
ParcCase load_parc_case(const std::string& dir, const Model& model);
// Case folders under <shared>/parc/cases, sorted.
std::vector<std::string> shared_case_dirs();

nlohmann::json read_json_file(const std::string& path);

// PARC's humanoid and its default body points (those of the shared PARC cases).
Model load_humanoid();
BodyPoints humanoid_body_points();

// `frames` frames played forward and backward (0..n-1, n-2..1, 0, ...): any length, no jumps.
MotionFrames ping_pong(const MotionFrames& motion, int frames);
// Rigid placement: rotate by `yaw` about z around the first frame's root, then move the
// first root to `start_xy` and shift heights by `dz`.
MotionFrames place_motion(const MotionFrames& motion, double yaw, const Eigen::Vector2d& start_xy,
                          double dz);
// Each body's points repeated `factor` times with a deterministic jitter of up to 1 cm:
// more points per body at the same geometry (for cost scaling).
BodyPoints densify(const BodyPoints& points, int factor);

// What a motion does on a terrain, judged with `exact` (an exact SDF of the true terrain).
struct ContactMeasures {
  std::vector<double> max_depth_per_frame;  // max over points of max(0, -phi)
  // Mean over the frame's contact bodies of max(0, min_p phi); 0 without contacts.
  std::vector<double> contact_gap_per_frame;
  double max_depth = 0.0;                   // over the motion
  double penetration_sum = 0.0;             // PENETRATION: sum of max(0, -phi) over points
  double penetrating_fraction = 0.0;        // fraction of points with phi < 0
  double contact_gap_mean = 0.0;  // mean over (t, b) with contact > 0.5 of max(0, min_p phi)
  int contact_count = 0;
  double sliding_distance = 0.0;  // sum of |xy step| of bodies in contact at t and t+1
};
ContactMeasures measure_contacts(const Model& model, const BodyPoints& points,
                                 const MotionFrames& motion, const SignedDistance& exact);

// optim's Adam (adam_minimize: PyTorch defaults, as SPEC) on the problem's TOTAL for `iters`
// iterations from the source motion.
struct OptimizationResult {
  MotionFrames motion;
  MotionParams params;
  LossValues initial, final;  // final: at the returned params
  double seconds = 0.0;
  int iterations = 0;
  std::string error;  // non-empty when an evaluation failed (names the term)
};
OptimizationResult optimize(MotionProblem& problem, const MotionFrames& source, int iters,
                            double step_size);

}  // namespace motionopt::experiments
