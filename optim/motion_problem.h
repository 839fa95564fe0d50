// The evaluator: PARC's loss as one function of the params with its gradient.
//
// One evaluation: FK once -> world sample points -> one batched SDF query (parallel over
// frame chunks) -> every enabled term (each adds its value and adjoints) -> point adjoints
// folded onto bodies -> one FK VJP -> direct param adjoints added. Bit-identical results
// for any number of TBB threads. Not thread-safe itself (it owns the workspace).
#pragma once

#include <array>
#include <string>

#include "geometry/signed_distance.h"
#include "kinematics/body_constraint.h"
#include "kinematics/motion.h"
#include "optim/loss_type.h"
#include "optim/loss_weights.h"
#include "optim/term_context.h"

namespace motionopt {

enum class ProblemKind {
  kTerrainContact,  // SPEC terms 1-9 (motion_terrain_contact_loss)
  kSimplified,      // terms 1-3 + JERK_SIMPLE, no terrain (simplified_motion_loss)
};

struct Evaluation {
  LossValues losses;  // unweighted terms (0 for disabled ones) and the weighted TOTAL
  std::string error;  // non-empty when a value or the gradient is not finite; names the term
  bool ok() const { return error.empty(); }
};

// Seconds spent per stage, accumulated over evaluations while profiling is on.
struct EvaluationProfile {
  int evaluations = 0;
  double forward_kinematics = 0, world_points = 0, sdf_query = 0, point_adjoints = 0,
         fk_vjp = 0;
  std::array<double, kNumLossTypes> terms{};
};

class MotionProblem {
 public:
  // `source`: the input motion (contacts T x B, or per contact body: see
  // align_contacts_to_bodies). `body_points`: one body-local list per body. `sdf` may be
  // null only for kSimplified. All references must outlive the problem.
  MotionProblem(const Model& model, const MotionFrames& source, const BodyPoints& body_points,
                const SignedDistance* sdf, const BodyConstraints& body_constraints,
                const LossWeights& weights, ProblemKind kind = ProblemKind::kTerrainContact);

  // Loss at `params` (T frames, the model's dofs); gradient of TOTAL into `gradient` when not
  // null. On a non-finite value or gradient, Evaluation::error names the term.
  Evaluation evaluate(const MotionParams& params, MotionParams* gradient);

  const Model& model() const { return model_; }
  const SourceMotion& source() const { return source_; }
  const LossWeights& weights() const { return weights_; }
  ProblemKind kind() const { return kind_; }
  int num_frames() const { return source_.params.num_frames(); }
  int num_points_per_frame() const { return layout_.num_points(); }
  const BodyStates& states() const { return states_; }  // FK of the last evaluation
  const WorldPoints& world_points() const { return points_; }
  // True when the term is computed (CONTACT and SLIDING are skipped at weight 0, as PARC).
  bool enabled(LossType type) const { return enabled_[static_cast<int>(type)]; }
  double weight(LossType type) const { return term_weight_[static_cast<int>(type)]; }

  void set_profiling(bool on) { profiling_ = on; }
  const EvaluationProfile& profile() const { return profile_; }
  void reset_profile() { profile_ = EvaluationProfile(); }

 private:
  // Evaluates with per-term weights `w` (a term with w == 0 adds no adjoints).
  LossValues evaluate_terms(const MotionParams& params, const std::array<double, kNumLossTypes>& w,
                            MotionParams* gradient);
  std::string diagnose_gradient(const MotionParams& params);

  const Model& model_;
  const SignedDistance* sdf_;
  LossWeights weights_;
  ProblemKind kind_;
  SourceMotion source_;
  BodyPointLayout layout_;
  ResolvedConstraints constraints_;
  std::array<bool, kNumLossTypes> enabled_{};
  std::array<double, kNumLossTypes> term_weight_{};
  bool needs_points_ = false;

  // Workspace, sized once.
  BodyStates states_;
  BodyAdjoints body_adjoints_;
  WorldPoints points_;
  std::vector<Vec3> point_adjoints_;
  MotionParams direct_;
  TermScratch scratch_;

  bool profiling_ = false;
  EvaluationProfile profile_;
};

// A motion's contacts per body (T x B): as given when already per body; expanded from the
// model's contact bodies (others 0) when given per contact body; zeros when absent. Throws
// std::invalid_argument naming both widths when the width matches neither.
std::vector<std::vector<double>> align_contacts_to_bodies(const Model& model,
                                                           const MotionFrames& motion);

}  // namespace motionopt
