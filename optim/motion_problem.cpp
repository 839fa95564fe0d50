#include "optim/motion_problem.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "optim/body_constraint_term.h"
#include "optim/contact_term.h"
#include "optim/jerk_simple_term.h"
#include "optim/jerk_term.h"
#include "optim/joint_rot_term.h"
#include "optim/parallel_frames.h"
#include "optim/penetration_term.h"
#include "optim/root_pos_term.h"
#include "optim/root_rot_term.h"
#include "optim/sliding_term.h"
#include "optim/smoothness_term.h"

namespace motionopt {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

using TermFunction = double (*)(const TermInputs&, double, TermScratch&, TermAdjoints*);
TermFunction term_function(LossType type) {
  switch (type) {
    case LossType::kRootPos: return root_pos_term;
    case LossType::kRootRot: return root_rot_term;
    case LossType::kJointRot: return joint_rot_term;
    case LossType::kSmoothness: return smoothness_term;
    case LossType::kPenetration: return penetration_term;
    case LossType::kContact: return contact_term;
    case LossType::kSliding: return sliding_term;
    case LossType::kBodyConstraint: return body_constraint_term;
    case LossType::kJerk: return jerk_term;
    case LossType::kJerkSimple: return jerk_simple_term;
    default: return nullptr;
  }
}

bool all_finite(const MotionParams& g) {
  return g.root_pos.allFinite() && g.root_exp_map.allFinite() && g.joint_dof.allFinite();
}

}  // namespace

std::vector<std::vector<double>> align_contacts_to_bodies(const Model& model,
                                                           const MotionFrames& motion) {
  const int T = motion.num_frames();
  const int B = model.num_bodies();
  std::vector<std::vector<double>> out(T, std::vector<double>(B, 0.0));
  if (motion.contacts.empty()) return out;
  if (static_cast<int>(motion.contacts.size()) != T) {
    throw std::invalid_argument("contacts: " + std::to_string(motion.contacts.size()) +
                                " rows, expected one per frame (" + std::to_string(T) + ")");
  }
  const std::vector<int>& contact_bodies = model.contact_body_indices();
  for (int t = 0; t < T; ++t) {
    const std::vector<double>& row = motion.contacts[t];
    if (static_cast<int>(row.size()) == B) {
      out[t] = row;
    } else if (row.size() == contact_bodies.size()) {
      for (size_t k = 0; k < row.size(); ++k) out[t][contact_bodies[k]] = row[k];
    } else {
      throw std::invalid_argument(
          "contacts: frame " + std::to_string(t) + " has " + std::to_string(row.size()) +
          " columns, expected " + std::to_string(B) + " (bodies) or " +
          std::to_string(contact_bodies.size()) + " (contact bodies)");
    }
  }
  return out;
}

MotionProblem::MotionProblem(const Model& model, const MotionFrames& source,
                             const BodyPoints& body_points, const SignedDistance* sdf,
                             const BodyConstraints& body_constraints, const LossWeights& weights,
                             ProblemKind kind)
    : model_(model), sdf_(sdf), weights_(weights), kind_(kind) {
  validate_motion(model, source, "source motion");
  if (const std::string why = weights.invalid_reason(); !why.empty()) {
    throw std::invalid_argument(why);
  }
  if (kind == ProblemKind::kTerrainContact && sdf == nullptr) {
    throw std::invalid_argument("MotionProblem: the terrain-contact loss needs a SignedDistance");
  }
  const int T = source.num_frames();
  const int B = model.num_bodies();
  if (T <= 0) throw std::invalid_argument("MotionProblem: the source motion has no frames");
  if (!(source.fps > 0.0)) throw std::invalid_argument("MotionProblem: source fps must be > 0");

  source_.fps = source.fps;
  source_.params = params_from_motion(model, source);
  forward_kinematics(model, source_.params, source_.states);
  source_.body_vel.resize(static_cast<size_t>(std::max(0, T - 1)) * B);
  source_.body_rot_vel.resize(source_.body_vel.size());
  for (int t = 0; t + 1 < T; ++t) {
    for (int b = 0; b < B; ++b) {
      source_.body_vel[t * B + b] = source_.states.position(t + 1, b) - source_.states.position(t, b);
      source_.body_rot_vel[t * B + b] =
          angle_between(source_.states.rotation(t, b), source_.states.rotation(t + 1, b));
    }
  }
  const std::vector<std::vector<double>> contacts = align_contacts_to_bodies(model, source);
  source_.contacts.resize(static_cast<size_t>(T) * B);
  for (int t = 0; t < T; ++t) {
    for (int b = 0; b < B; ++b) source_.contacts[t * B + b] = contacts[t][b];
  }

  layout_ = kind == ProblemKind::kTerrainContact ? make_body_point_layout(body_points, B)
                                                  : make_body_point_layout(BodyPoints(B), B);
  if (kind == ProblemKind::kTerrainContact) {
    constraints_ = resolve_body_constraints(model, body_constraints, layout_, T);
  } else {
    constraints_.sliding_mask.assign(static_cast<size_t>(std::max(0, T - 1)) * B, 0);
  }

  auto set = [&](LossType type, bool on, double w) {
    enabled_[static_cast<int>(type)] = on;
    term_weight_[static_cast<int>(type)] = on ? w : 0.0;
  };
  const bool full = kind == ProblemKind::kTerrainContact;
  set(LossType::kRootPos, true, weights.w_root_pos);
  set(LossType::kRootRot, true, weights.w_root_rot);
  set(LossType::kJointRot, true, weights.w_joint_rot);
  set(LossType::kSmoothness, full, weights.w_smoothness);
  set(LossType::kPenetration, full, weights.w_penetration);
  set(LossType::kContact, full && weights.w_contact != 0.0, weights.w_contact);
  set(LossType::kSliding, full && weights.w_sliding != 0.0, weights.w_sliding);
  set(LossType::kBodyConstraint, full, weights.w_body_constraints);
  set(LossType::kJerk, full, weights.w_jerk);
  set(LossType::kJerkSimple, !full, weights.w_jerk);
  needs_points_ = full && layout_.num_points() > 0;

  const size_t num_world = static_cast<size_t>(T) * layout_.num_points();
  points_.pos.resize(num_world);
  points_.phi.resize(num_world);
  point_adjoints_.resize(num_world);
}

Evaluation MotionProblem::evaluate(const MotionParams& params, MotionParams* gradient) {
  Evaluation result;
  result.losses = evaluate_terms(params, term_weight_, gradient);
  for (int i = 0; i < kNumLossTypes; ++i) {
    if (!std::isfinite(result.losses.values[i])) {
      result.error = std::string("non-finite value of ") +
                     loss_type_name(static_cast<LossType>(i)) + " (" +
                     std::to_string(result.losses.values[i]) + ")";
      return result;
    }
  }
  if (gradient && !all_finite(*gradient)) {
    result.error = diagnose_gradient(params);
    // The gradient buffer must describe the same params; recompute it.
    evaluate_terms(params, term_weight_, gradient);
  }
  return result;
}

std::string MotionProblem::diagnose_gradient(const MotionParams& params) {
  MotionParams g;
  std::string culprits;
  for (int i = 0; i < kNumLossTypes; ++i) {
    if (i == static_cast<int>(LossType::kTotal) || term_weight_[i] == 0.0) continue;
    std::array<double, kNumLossTypes> w{};
    w[i] = term_weight_[i];
    evaluate_terms(params, w, &g);
    if (!all_finite(g)) {
      culprits += (culprits.empty() ? "" : ", ") + std::string(loss_type_name(static_cast<LossType>(i)));
    }
  }
  if (culprits.empty()) culprits = "the forward-kinematics VJP";
  return "non-finite gradient from " + culprits;
}

LossValues MotionProblem::evaluate_terms(const MotionParams& params,
                                         const std::array<double, kNumLossTypes>& w,
                                         MotionParams* gradient) {
  const int T = num_frames();
  const int B = model_.num_bodies();
  const int P = layout_.num_points();
  if (params.num_frames() != T || params.joint_dof.cols() != model_.num_dofs() ||
      params.root_pos.cols() != 3 || params.root_exp_map.rows() != T ||
      params.joint_dof.rows() != T) {
    throw std::invalid_argument("MotionProblem::evaluate: params have " +
                                std::to_string(params.num_frames()) + " frames and " +
                                std::to_string(params.joint_dof.cols()) + " dofs, expected " +
                                std::to_string(T) + " and " + std::to_string(model_.num_dofs()));
  }
  const bool want = gradient != nullptr;
  auto tic = Clock::now();
  forward_kinematics(model_, params, states_);
  if (profiling_) profile_.forward_kinematics += seconds_since(tic);

  const bool sdf_gradients =
      want && (w[static_cast<int>(LossType::kPenetration)] != 0.0 ||
               w[static_cast<int>(LossType::kContact)] != 0.0);
  if (needs_points_) {
    tic = Clock::now();
    for_each_index(T, 30.0 * P, [&](int t) {
      for (int b = 0; b < B; ++b) {
        const Mat3 R = states_.rotation(t, b).toRotationMatrix();
        const Vec3& p = states_.position(t, b);
        for (int i = layout_.body_offset[b]; i < layout_.body_offset[b + 1]; ++i) {
          points_.pos[t * P + i] = R * layout_.local[i] + p;
        }
      }
    });
    if (profiling_) profile_.world_points += seconds_since(tic);
    tic = Clock::now();
    if (sdf_gradients) points_.phi_grad.resize(points_.pos.size());
    const int chunk_frames = std::max(1, 2048 / std::max(1, P));
    const int chunks = (T + chunk_frames - 1) / chunk_frames;
    for_each_index(chunks, 1e5, [&](int c) {
      const size_t first = static_cast<size_t>(c) * chunk_frames * P;
      const size_t count = static_cast<size_t>(std::min(T, (c + 1) * chunk_frames) - c * chunk_frames) * P;
      sdf_->query(points_.pos.data() + first, count, points_.phi.data() + first,
                  sdf_gradients ? points_.phi_grad.data() + first : nullptr);
    });
    if (profiling_) profile_.sdf_query += seconds_since(tic);
  }

  if (want) {
    body_adjoints_.resize_and_zero(T, B);
    std::fill(point_adjoints_.begin(), point_adjoints_.end(), Vec3::Zero());
    if (direct_.num_frames() != T || direct_.joint_dof.cols() != model_.num_dofs()) {
      direct_ = MotionParams::zeros(T, model_.num_dofs());
    } else {
      direct_.root_pos.setZero();
      direct_.root_exp_map.setZero();
      direct_.joint_dof.setZero();
    }
  }
  TermAdjoints adjoints{body_adjoints_, point_adjoints_, direct_};
  const TermInputs inputs{model_, source_, layout_, constraints_, params,
                          states_, points_, weights_.max_jerk};

  LossValues losses;
  double total = 0.0;
  for (int i = 0; i < kNumLossTypes; ++i) {
    if (!enabled_[i]) continue;
    const LossType type = static_cast<LossType>(i);
    tic = Clock::now();
    const double value =
        term_function(type)(inputs, w[i], scratch_, (want && w[i] != 0.0) ? &adjoints : nullptr);
    if (profiling_) profile_.terms[i] += seconds_since(tic);
    losses.values[i] = value;
    total += w[i] * value;
  }
  losses[LossType::kTotal] = total;

  if (want) {
    tic = Clock::now();
    if (needs_points_) {
      // Fold point adjoints onto their bodies: dL/dp += g, world rotation adjoint += arm x g.
      for_each_index(T, 12.0 * P, [&](int t) {
        for (int b = 0; b < B; ++b) {
          const Vec3& p = states_.position(t, b);
          Vec3 dp = Vec3::Zero(), dr = Vec3::Zero();
          for (int i = t * P + layout_.body_offset[b]; i < t * P + layout_.body_offset[b + 1]; ++i) {
            const Vec3& g = point_adjoints_[i];
            dp += g;
            dr += (points_.pos[i] - p).cross(g);
          }
          body_adjoints_.pos[t * B + b] += dp;
          body_adjoints_.rot[t * B + b] += dr;
        }
      });
    }
    if (profiling_) profile_.point_adjoints += seconds_since(tic);
    tic = Clock::now();
    forward_kinematics_vjp(model_, params, states_, body_adjoints_, *gradient);
    gradient->root_pos += direct_.root_pos;
    gradient->root_exp_map += direct_.root_exp_map;
    gradient->joint_dof += direct_.joint_dof;
    if (profiling_) profile_.fk_vjp += seconds_since(tic);
  }
  if (profiling_) ++profile_.evaluations;
  return losses;
}

}  // namespace motionopt
