// PARC's optimization entry points, under PARC's names (optimization/motion_optimization.py):
// the loss functions and the Adam drivers. Weights and options use PARC's keys.
#pragma once

#include <functional>
#include <limits>
#include <string>

#include "geometry/signed_distance.h"
#include "kinematics/body_constraint.h"
#include "kinematics/motion.h"
#include "optim/adam.h"
#include "optim/body_point_layout.h"
#include "optim/contact_model.h"
#include "optim/lbfgs.h"
#include "optim/loss_type.h"
#include "optim/loss_weights.h"

namespace motionopt {

struct LossResult {
  double total = 0.0;
  LossMap losses;  // every term the problem defines (unweighted) and TOTAL
};

// SPEC terms 1-9 of `target` against `source` (its params, FK and contacts), gradient of
// TOTAL into `gradient` when not null. Throws std::runtime_error on a non-finite result.
// `contact`: PARC's contact model by default (see contact_model.h).
LossResult motion_terrain_contact_loss(const MotionParams& target, const MotionFrames& source,
                                       const BodyPoints& body_points, const SignedDistance& terrain,
                                       const Model& char_model, const LossWeights& weights,
                                       const BodyConstraints& body_constraints,
                                       MotionParams* gradient = nullptr,
                                       const ContactModelOptions& contact = {});
// PARC's localized variant only restricts its brute-force SDF to a patch under the character
// for speed; with an exact SDF backend it is the same function.
LossResult motion_terrain_contact_loss_localized(
    const MotionParams& target, const MotionFrames& source, const BodyPoints& body_points,
    const SignedDistance& terrain, const Model& char_model, const LossWeights& weights,
    const BodyConstraints& body_constraints, MotionParams* gradient = nullptr);
// Terms 1-3 and JERK_SIMPLE (weights w_root_pos, w_root_rot, w_joint_rot, w_jerk).
LossResult simplified_motion_loss(const MotionParams& target, const MotionFrames& source,
                                  const Model& char_model, const LossWeights& weights,
                                  MotionParams* gradient = nullptr);

enum class Optimizer {
  kAdam,   // PyTorch's Adam, PARC's optimizer (the default)
  kLbfgs,  // L-BFGS with a Wolfe line search (optim/lbfgs.h); step_size is not used
};

struct OptimizationOptions {
  Optimizer optimizer = Optimizer::kAdam;
  int num_iters = 200;  // Adam steps, or accepted L-BFGS steps (see OptimizationReport)
  double step_size = 1e-3;
  // Stop as soon as an accepted iterate's TOTAL is at most this (time-to-quality runs);
  // -inf: never.
  double stop_at_total = -std::numeric_limits<double>::infinity();
  // L-BFGS minimises the loss with JERK's, PENETRATION's and CONTACT's kinks rounded over this
  // width (m; optim/soft_hinge.h), which lies a little below the exact loss; its log and
  // on_iteration see the rounded losses, the report the exact ones, and stop_at_total is
  // checked on the exact TOTAL (one more evaluation, counted, for each iterate whose rounded
  // TOTAL is below it). 0: the exact loss. Measured to PARC's final TOTAL (evaluations,
  // TEASER and SFU): exact 127 and 32; 2e-4 m 77 and 32; 5e-4 m 66 and 33; 1e-3 m 83 and 32;
  // 2e-3 m 75 and 34; 5e-3 m 95 and 43. PARC's num_iters as steps (200 and 100): exact 219
  // evaluations to 72.88 and 118 to 16.16; 5e-4 m 247 to 70.70 and 117 to 14.77. (Rounding
  // above the kink instead, an upper bound, stalled after 100 steps on TEASER: culling leaves
  // points just outside unqueried, whose rounded PENETRATION is then missing, and the line
  // search met the jumps.)
  double lbfgs_smoothing = 5e-4;
  LossWeights weights;
  ContactModelOptions contact;  // PARC's by default
  std::string exp_name;    // names the run in logs
  bool use_wandb = false;  // see optimization_logger.h
  std::string log_file;    // JSON lines; empty: none
  bool print_progress = true;
  int log_every = 25;
  // Called after every evaluation (0-based iteration, seconds so far, the iterate's terms) on
  // the calling thread; returning false stops the run (AdamTermination::kUserStop) and the
  // last iterate is returned. Lets a caller show progress or honour an interrupt.
  std::function<bool(int iteration, double elapsed_seconds, const LossValues& losses)>
      on_iteration;
};

struct OptimizationReport {
  AdamSummary adam;    // when optimizer == kAdam
  LbfgsSummary lbfgs;  // when optimizer == kLbfgs
  int iterations = 0;   // steps taken by the optimizer that ran
  int evaluations = 0;  // loss + gradient evaluations (Adam: one per step, +1 when stopped early)
  LossValues initial_losses;  // at the source
  LossValues final_losses;    // at the returned motion
  MotionParams params;        // the returned motion's params
  std::string error;          // non-empty after a numerical failure (names the term)
  bool ok() const { return error.empty(); }
};

// The optimizer from the source for num_iters steps (Adam at step_size); returns the optimized frames with the
// source's contacts, fps and loop mode. On a NaN/Inf the run stops, the error (naming the
// term) goes to stderr and `report`, and the last finite iterate is returned.
MotionFrames motion_contact_optimization(const MotionFrames& src_motion_frames,
                                         const BodyPoints& body_points,
                                         const SignedDistance& terrain, const Model& char_model,
                                         const OptimizationOptions& options,
                                         const BodyConstraints& body_constraints = {},
                                         OptimizationReport* report = nullptr);

// True when a terrain-contact problem this small runs all its loops on the calling thread,
// without TBB (motion_contact_optimization does so by itself; callers may do the same for
// the work around it).
bool runs_on_one_thread(int num_frames, const BodyPoints& body_points);

MotionFrames simplified_motion_optimization(const MotionFrames& src_motion_frames,
                                            const Model& char_model,
                                            const OptimizationOptions& options,
                                            OptimizationReport* report = nullptr);

}  // namespace motionopt
