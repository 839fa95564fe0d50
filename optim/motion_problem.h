// The evaluator: PARC's loss as one function of the params with its gradient.
//
// One evaluation: FK once -> world sample points -> one batched SDF query (parallel over
// frame chunks) -> every enabled term (each adds its value and adjoints) -> point adjoints
// folded onto bodies -> one FK VJP -> direct param adjoints added. Bit-identical results
// for any number of TBB threads. Not thread-safe itself (it owns the workspace).
#pragma once

#include <array>
#include <memory>
#include <string>

#include "geometry/signed_distance.h"
#include "kinematics/body_constraint.h"
#include "kinematics/forward_kinematics.h"
#include "kinematics/motion.h"
#include "optim/contact_model.h"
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
  double forward_kinematics = 0, world_points = 0, sdf_query = 0, point_adjoints = 0, fk_vjp = 0;
  // Part of sdf_query: choosing the points that need a query, and with culling placing the
  // world points of the bodies that need them (world_points is then 0).
  double query_culling = 0;
  std::array<double, kNumLossTypes> terms{};
};

class MotionProblem {
 public:
  // `source`: the input motion (contacts T x B, or per contact body: see
  // align_contacts_to_bodies). `body_points`: one body-local list per body. `sdf` may be
  // null only for kSimplified. All references must outlive the problem. `contact`: with
  // ContactModel::kPlant, SLIDING is off and PLANT is on (at w_plant; kTerrainContact only).
  MotionProblem(const Model& model, const MotionFrames& source, const BodyPoints& body_points,
                const SignedDistance* sdf, const BodyConstraints& body_constraints,
                const LossWeights& weights, ProblemKind kind = ProblemKind::kTerrainContact,
                const ContactModelOptions& contact = {});
  ~MotionProblem();
  MotionProblem(const MotionProblem&) = delete;
  MotionProblem& operator=(const MotionProblem&) = delete;

  // Loss at `params` (T frames, the model's dofs); gradient of TOTAL into `gradient` when not
  // null. On a non-finite value or gradient, Evaluation::error names the term.
  Evaluation evaluate(const MotionParams& params, MotionParams* gradient);

  const Model& model() const { return model_; }
  const SourceMotion& source() const { return source_; }
  const LossWeights& weights() const { return weights_; }
  ProblemKind kind() const { return kind_; }
  const ContactModelOptions& contact_model() const { return contact_; }
  int num_frames() const { return source_.params.num_frames(); }
  int num_points_per_frame() const { return layout_.num_points(); }
  const BodyStates& states() const { return states_; }  // FK of the last evaluation
  // World points of the last evaluation. With culling, the points of a body proven clear of
  // the terrain without a contact label (and not read by a constraint) are not placed: their
  // pos is stale and their phi +inf.
  const WorldPoints& world_points() const { return points_; }
  // True when the term is computed (CONTACT and SLIDING are skipped at weight 0, as PARC;
  // PLANT only with the plant contact model).
  bool enabled(LossType type) const { return enabled_[static_cast<int>(type)]; }
  double weight(LossType type) const { return term_weight_[static_cast<int>(type)]; }

  // Query culling: with the terrain's distance bound (geometry/distance_bound.h; by default
  // the SDF's own, SignedDistance::distance_bound), points of bodies whose contact label is 0
  // (or all points when CONTACT is off) that are surely outside are not sent to the SDF: they
  // cannot penetrate and no term reads their distance; of a labelled body only the points
  // that may hold its first minimum of max(0, phi) are sent. Culled points' world_points().phi
  // is +inf. Results are identical with or without culling for an exact backend; an
  // approximate backend is trusted to agree with the bound about which points are outside.
  // Null turns culling off. The bound must outlive the problem.
  void set_distance_bound(const DistanceBound* bound);
  // Points sent to the SDF in the last evaluation.
  std::size_t last_query_count() const { return last_query_count_; }
  // Contact-labelled body-frames that, in the last evaluation, kept the candidates of an
  // earlier marking (exact backends: their motion since could not change the minimum).
  std::size_t last_kept_candidate_bodies() const { return last_kept_candidate_bodies_; }

  // `thread_cpu_clock`: time stages with this thread's CPU clock instead of the wall clock
  // (meaningful when running single-threaded on a busy machine).
  // Rounds the kinks of JERK, PENETRATION and CONTACT at this width (m; optim/soft_hinge.h)
  // in every later evaluation; 0 (the default): PARC's exact terms.
  void set_kink_smoothing(double width) { kink_smoothing_ = width; }
  double kink_smoothing() const { return kink_smoothing_; }
  void set_profiling(bool on, bool thread_cpu_clock = false) {
    profiling_ = on;
    cpu_clock_ = thread_cpu_clock;
  }
  const EvaluationProfile& profile() const { return profile_; }
  // The FK VJP's scratch, kept across evaluations (one slot per thread that ran a frame).
  const KinematicsWorkspace& fk_workspace() const { return fk_workspace_; }
  void reset_profile() { profile_ = EvaluationProfile(); }

 private:
  // Evaluates with per-term weights `w` (a term with w == 0 adds no adjoints).
  LossValues evaluate_terms(const MotionParams& params, const std::array<double, kNumLossTypes>& w,
                            MotionParams* gradient);
  std::string diagnose_gradient(const MotionParams& params);
  // `fk_params`: run each frame's forward kinematics first (null: states_ are current).
  void query_culled(bool gradients, const MotionParams* fk_params);
  // World positions of body b's points in frame t (`only`, when set: the `only_count` points
  // it lists, by index in the clip's points).
  void place_body_points(int t, int b, const int* only = nullptr, int only_count = 0);
  // Frame t's body adjoints and direct gradient rows back to +0.
  void zero_frame_adjoints(int t);
  // A ball around the middle of body b's points in frame t that holds all of them.
  void body_ball(int t, int b, Vec3* centre, double* radius) const;
  // Contact-labelled bodies: keeps the last marking's candidates while the body's motion
  // since then cannot have brought another point to the minimum (appends them to frame t's
  // queries at *n); false: mark again. certify_* records that marking's bound afterwards.
  bool keep_contact_candidates(int t, int b, int* n);
  void certify_contact_candidates(int t, int b);
  // Frame t's point adjoints onto its bodies: every point, or only those that can be non-zero
  // (which it zeroes once read).
  void fold_point_adjoints_dense(int t);
  void fold_point_adjoints_sparse(int t);

  const Model& model_;
  const SignedDistance* sdf_;
  LossWeights weights_;
  ProblemKind kind_;
  ContactModelOptions contact_;
  SourceMotion source_;
  BodyPointLayout layout_;
  ResolvedConstraints constraints_;
  std::array<bool, kNumLossTypes> enabled_{};
  std::array<double, kNumLossTypes> term_weight_{};
  bool needs_points_ = false;
  const DistanceBound* bound_ = nullptr;  // culling when set
  bool exact_sdf_ = false;                 // the SDF's values bound their neighbourhood
  std::size_t last_query_count_ = 0;
  std::size_t last_kept_candidate_bodies_ = 0;

  // Workspace, sized once.
  BodyStates states_;
  BodyAdjoints body_adjoints_;
  WorldPoints points_;
  std::vector<Vec3> point_adjoints_;
  // Points of frame t (ascending, t * P + i) that BODY_CONSTRAINT may give an adjoint:
  // constraint_points_[constraint_point_begin_[t] ..).
  std::vector<int> constraint_points_, constraint_point_begin_;
  bool point_adjoints_zero_ = true;  // every entry is +0 (the sparse fold zeroes what it reads)
  // T * B: 1 where BODY_CONSTRAINT reads the body's points in that frame (culling must place
  // them even when the body is proven clear); PLANT reads every point.
  std::vector<unsigned char> point_constrained_;
  std::vector<unsigned char> query_mask_;  // T * P
  // T * P: frame t's queried points at [frame_query_begin_[t], frame_query_end_[t]), from
  // t * P on; the query_* arrays hold the backend's inputs and answers, a fixed number of
  // slots per frame.
  std::vector<int> frame_queries_;
  std::vector<int> frame_query_begin_, frame_query_end_;  // T
  std::vector<Vec3> query_pos_, query_grad_;
  std::vector<double> query_phi_;
  std::vector<int> hint_cells_, query_hints_;  // the backend's warm starts, per point
  std::vector<double> bound_lower_, bound_upper_;  // T * P culling scratch
  std::vector<Vec3> body_centre_;    // B: body-local centre of a ball holding its points
  std::vector<double> body_radius_;  // B: that ball's radius
  // T * B: where each body-frame's ball was last proven clear of the terrain, and by how much
  // (-inf: never). Only bounds, like the anchors: results do not depend on them.
  std::vector<Vec3> ball_centre_;
  std::vector<double> ball_lower_;
  // T * B, contact-labelled bodies of an exact backend: the pose of the last full marking and
  // the lower bound on phi it proved at the points that were not candidates (-inf: none), and
  // whether that bound is still to be computed after the frame's queries.
  std::vector<Quat> candidates_rot_;
  std::vector<Vec3> candidates_pos_;
  std::vector<double> candidates_lower_;
  std::vector<unsigned char> candidates_pending_;
  // The candidates of body-frame (t, b): candidate_count_[t * B + b] indices from the body's
  // first slot of candidate_points_ (T * P) on.
  std::vector<int> candidate_points_, candidate_count_;
  std::vector<int> frame_kept_candidates_;  // T: bodies that kept them in this evaluation
  std::vector<double> body_reach_;          // B: farthest point from the body's origin
  // Exact backend only: where each point's exact phi was last computed, and that phi (NaN:
  // never). Used only as bounds, so results do not depend on the history.
  std::vector<Vec3> anchor_pos_;
  std::vector<double> anchor_phi_;  // T * P
  MotionParams direct_;
  // body_adjoints_ and direct_ are all +0: the fused reverse pass zeroes each frame's once read.
  bool frame_adjoints_zero_ = false;
  // One per term (their frame passes run together), and SMOOTHNESS's velocity errors shared
  // with SLIDING.
  std::array<TermScratch, kNumLossTypes> term_scratch_;
  VelocityErrors velocity_errors_;
  KinematicsWorkspace fk_workspace_;  // per-thread VJP scratch, allocated by the first call

  double kink_smoothing_ = 0.0;
  bool profiling_ = false;
  bool cpu_clock_ = false;
  double now() const;
  EvaluationProfile profile_;
};

// A motion's contacts per body (T x B): as given when already per body; expanded from the
// model's contact bodies (others 0) when given per contact body; zeros when absent. Throws
// std::invalid_argument naming both widths when the width matches neither.
std::vector<std::vector<double>> align_contacts_to_bodies(const Model& model,
                                                          const MotionFrames& motion);

}  // namespace motionopt
