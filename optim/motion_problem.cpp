#include "optim/motion_problem.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>

#include "optim/body_constraint_term.h"
#include "optim/contact_term.h"
#include "optim/jerk_simple_term.h"
#include "optim/jerk_term.h"
#include "optim/joint_limit_term.h"
#include "optim/joint_rot_term.h"
#include "optim/parallel_frames.h"
#include "optim/penetration_term.h"
#include "optim/plant_term.h"
#include "optim/root_pos_term.h"
#include "optim/root_rot_term.h"
#include "optim/sliding_term.h"
#include "optim/smoothness_term.h"

namespace motionopt {
namespace {

const FramedTerm* framed_term(LossType type) {
  switch (type) {
    case LossType::kRootPos:
      return &kRootPosTerm;
    case LossType::kRootRot:
      return &kRootRotTerm;
    case LossType::kJointRot:
      return &kJointRotTerm;
    case LossType::kSmoothness:
      return &kSmoothnessTerm;
    case LossType::kPenetration:
      return &kPenetrationTerm;
    case LossType::kContact:
      return &kContactTerm;
    case LossType::kSliding:
      return &kSlidingTerm;
    case LossType::kBodyConstraint:
      return &kBodyConstraintTerm;
    case LossType::kJerk:
      return &kJerkTerm;
    case LossType::kJerkSimple:
      return &kJerkSimpleTerm;
    case LossType::kJointLimit:
      return &kJointLimitTerm;
    case LossType::kPlant:
      return &kPlantTerm;
    default:
      return nullptr;
  }
}

constexpr double kAnchorMargin = 1e-9;  // covers the rounding of |x - anchor|
// How far above a contact body's minimum its other points are proven to lie, at most (m): the
// room its motion has before the candidates must be marked again. The terrain's window grows
// with it, which weakens the bound near steps. SFU's 100 iterations: 0.01 re-marked 2401 of
// 10100 kept bodies for want of room, 0.03 fewer (1.4% fewer instructions); 0.06 gained nothing
// more.
constexpr double kCandidateReach = 0.03;
// Backend input and output slots per frame: a frame queries in batches of this many, so that
// the slots cost 64 x 60 bytes a frame however many points it has (a frame of a short clip
// queries a few dozen).
constexpr int kQuerySlotsPerFrame = 64;

// The points of x[0..n) whose `need` is set and that may be inside or on the terrain keep it;
// the others (phi > 0 proven) lose it. Cheapest proofs first: the exact phi at the point's
// anchor (phi is 1-Lipschitz), then the terrain's bound within reach 0 of the body's ball
// (for a heightfield one window maximum for the whole body), then the point's own bounds.
// `anchor_distance` (may be null): |x[k] - anchor[k]| where anchor_phi[k] is not NaN.
void keep_possibly_inside(const DistanceBound& bound, const Vec3& centre, double radius,
                          const Vec3* x, int n, const Vec3* anchor, const double* anchor_phi,
                          const double* anchor_distance, unsigned char* need) {
  constexpr int kBatch = 64;
  int index[kBatch];
  Vec3 pos[kBatch];
  double lower[kBatch], upper[kBatch];
  for (int first = 0; first < n; first += kBatch) {
    const int end = std::min(n, first + kBatch);
    int m = 0;
    for (int k = first; k < end; ++k) {
      if (!need[k]) continue;
      if (anchor) {
        const double moved = anchor_distance && !std::isnan(anchor_phi[k])
                                 ? anchor_distance[k]
                                 : (x[k] - anchor[k]).norm();
        if (anchor_phi[k] - moved - kAnchorMargin > 0.0) {
          need[k] = 0;
          continue;
        }
      }
      index[m] = k;
      pos[m++] = x[k];
    }
    if (m == 0) continue;
    bound.lower_bounds_within_reach(centre, radius, 0.0, pos, m, lower);
    int left = 0;
    for (int q = 0; q < m; ++q) {
      if (lower[q] > 0.0) {
        need[index[q]] = 0;
      } else {
        index[left] = index[q];
        pos[left++] = pos[q];
      }
    }
    if (left == 0) continue;
    bound.point_bounds(pos, left, lower, upper);
    for (int q = 0; q < left; ++q) need[index[q]] = !(lower[q] > 0.0);
  }
}

// Marks which points of one body-frame need an exact distance, from the terrain's bounds.
// - Whole body surely outside (ball bound > 0): no point can be inside; without a contact
//   label none needs a query.
// - Without a contact label: the points that may be inside (PENETRATION).
// - With one and a point surely not outside: the same (the minimum of max(0, phi) is 0 and
//   its first index is among those points; all others have phi > 0).
// - Else CONTACT needs the first argmin of max(0, phi): u = min_i upper_i bounds the minimum
//   from above, and a point whose lower bound within reach u exceeds u has phi_i > u, so it
//   can neither be the argmin nor tie with it.
// `anchor` / `anchor_phi` (may be null): a position per point where the exact phi is known
// (NaN: unknown); phi being 1-Lipschitz, phi(x) lies within |x - anchor| of it. Where some
// point has one, the anchors alone give the upper bound u (any point's bound bounds the
// minimum; the argmin's anchor, last queried, is tight), without per-point terrain bounds.
// `lower`, `upper`: scratch of n values. Returns false when no point needs a query (`need`
// is then left as it was).
// Without a contact label the caller has tried ball_clear first.
bool mark_body_queries(const DistanceBound& bound, const Vec3& centre, double radius, const Vec3* x,
                       int n, bool contact, const Vec3* anchor, const double* anchor_phi,
                       double* lower, double* upper, unsigned char* need) {
  if (!contact) {
    std::fill(need, need + n, 1);
    keep_possibly_inside(bound, centre, radius, x, n, anchor, anchor_phi, nullptr, need);
    return true;
  }
  bool surely_touching = false;
  double u = std::numeric_limits<double>::infinity();
  bool any_anchored = false;
  if (anchor) {
    for (int k = 0; k < n; ++k) {
      if (std::isnan(anchor_phi[k])) continue;
      any_anchored = true;
      upper[k] = (x[k] - anchor[k]).norm();  // kept: the checks below use it again
      const double above = anchor_phi[k] + upper[k] + kAnchorMargin;
      surely_touching |= above <= 0.0;
      u = std::min(u, above);
    }
  }
  if (!any_anchored) {
    bound.point_bounds(x, n, lower, upper);
    for (int k = 0; k < n; ++k) {
      surely_touching |= upper[k] <= 0.0;
      u = std::min(u, upper[k]);
    }
  }
  if (surely_touching) {
    std::fill(need, need + n, 1);
    keep_possibly_inside(bound, centre, radius, x, n, anchor, anchor_phi,
                         any_anchored ? upper : nullptr, need);
    return true;
  }
  if (!(u < std::numeric_limits<double>::infinity())) {
    std::fill(need, need + n, 1);
    return true;
  }
  bound.lower_bounds_within_reach(centre, radius, u, x, n, lower);
  for (int k = 0; k < n; ++k) {
    need[k] = !(lower[k] > u);
    if (need[k] && anchor && !std::isnan(anchor_phi[k])) {
      need[k] = anchor_phi[k] - upper[k] - kAnchorMargin <= u;
    }
  }
  return true;
}

// True when the body's ball (`centre`, `radius`) is proven clear of the terrain.
// `ball_centre` / `ball_lower` (in, out): where the body's ball last was proven clear, and
// its proven lower bound on phi over the ball (-inf: none). The ball moved by d is within the
// old one grown by d, so (phi being 1-Lipschitz) ball_lower - d still bounds it: while that
// stays > 0 the terrain is not asked again.
bool ball_clear(const DistanceBound& bound, const Vec3& centre, double radius, Vec3* ball_centre,
                double* ball_lower) {
  if (*ball_lower - (centre - *ball_centre).norm() - kAnchorMargin > 0.0) return true;
  const double clear = bound.ball_lower_bound(centre, radius);
  if (!(clear > 0.0)) return false;
  *ball_centre = centre;
  *ball_lower = clear;
  return true;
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
      throw std::invalid_argument("contacts: frame " + std::to_string(t) + " has " +
                                  std::to_string(row.size()) + " columns, expected " +
                                  std::to_string(B) + " (bodies) or " +
                                  std::to_string(contact_bodies.size()) + " (contact bodies)");
    }
  }
  return out;
}

MotionProblem::MotionProblem(const Model& model, const MotionFrames& source,
                             const BodyPoints& body_points, const SignedDistance* sdf,
                             const BodyConstraints& body_constraints, const LossWeights& weights,
                             ProblemKind kind, const ContactModelOptions& contact)
    : model_(model), sdf_(sdf), weights_(weights), kind_(kind), contact_(contact) {
  validate_motion(model, source, "source motion");
  if (const std::string why = weights.invalid_reason(); !why.empty()) {
    throw std::invalid_argument(why);
  }
  if (const std::string why = contact.invalid_reason(); !why.empty()) {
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
      source_.body_vel[t * B + b] =
          source_.states.position(t + 1, b) - source_.states.position(t, b);
      source_.body_rot_vel[t * B + b] =
          angle_between(source_.states.rotation(t, b), source_.states.rotation(t + 1, b));
    }
  }
  const std::vector<std::vector<double>> contacts = align_contacts_to_bodies(model, source);
  source_.contacts.resize(static_cast<size_t>(T) * B);
  for (int t = 0; t < T; ++t) {
    for (int b = 0; b < B; ++b) source_.contacts[t * B + b] = contacts[t][b];
  }

  const bool plant = kind == ProblemKind::kTerrainContact && contact.model == ContactModel::kPlant;
  layout_ = kind == ProblemKind::kTerrainContact ? make_body_point_layout(body_points, B)
                                                 : make_body_point_layout(BodyPoints(B), B);
  if (plant) source_.plant = make_plant_data(source_.contacts, source_.states, layout_, sdf, contact);
  point_constrained_.assign(static_cast<size_t>(T) * B, 0);
  if (kind == ProblemKind::kTerrainContact) {
    constraints_ = resolve_body_constraints(model, body_constraints, layout_, T);
    const int P = layout_.num_points();
    constraint_point_begin_.assign(static_cast<size_t>(T) + 1, 0);
    for (int t = 0; t < T; ++t) {
      const size_t from = constraint_points_.size();
      for (int e = constraints_.frame_begin[t]; e < constraints_.frame_begin[t + 1]; ++e) {
        const ResolvedConstraint& c = constraints_.entries[constraints_.by_frame[e]];
        if (c.kind == ResolvedConstraint::Kind::kSphere) continue;  // adjoints on the body
        point_constrained_[t * B + c.body] = 1;
        if (c.kind == ResolvedConstraint::Kind::kSole) {
          for (int i : c.sole_layout_points) constraint_points_.push_back(t * P + i);
        } else {
          const int first = t * P + layout_.body_offset[c.body];
          for (int i = first; i < first + c.num_sole_points; ++i) constraint_points_.push_back(i);
        }
      }
      std::sort(constraint_points_.begin() + from, constraint_points_.end());
      constraint_points_.erase(
          std::unique(constraint_points_.begin() + from, constraint_points_.end()),
          constraint_points_.end());
      constraint_point_begin_[t + 1] = static_cast<int>(constraint_points_.size());
    }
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
  set(LossType::kSliding, full && !plant && weights.w_sliding != 0.0, weights.w_sliding);
  set(LossType::kBodyConstraint, full, weights.w_body_constraints);
  set(LossType::kJerk, full, weights.w_jerk);
  set(LossType::kJerkSimple, !full, weights.w_jerk);
  set(LossType::kJointLimit, true, weights.w_joint_limits);  // always reported, cheap
  set(LossType::kPlant, plant && weights.w_plant != 0.0, weights.w_plant);
  needs_points_ = full && layout_.num_points() > 0;

  set_distance_bound(sdf ? sdf->distance_bound() : nullptr);
  exact_sdf_ = sdf && sdf->exact();
  hint_cells_.assign(static_cast<size_t>(T) * layout_.num_points(), -1);
  if (exact_sdf_) {
    anchor_pos_.assign(hint_cells_.size(), Vec3::Zero());
    anchor_phi_.assign(hint_cells_.size(), std::numeric_limits<double>::quiet_NaN());
  }
  // Each body's points lie in a ball around the middle of their box (tighter than around the
  // body's origin, which sits at a joint, so more bodies are proven clear of the terrain).
  ball_centre_.assign(static_cast<size_t>(T) * B, Vec3::Zero());
  ball_lower_.assign(ball_centre_.size(), -std::numeric_limits<double>::infinity());
  body_centre_.assign(B, Vec3::Zero());
  body_radius_.assign(B, 0.0);
  for (int b = 0; b < B; ++b) {
    if (layout_.count(b) == 0) continue;
    Vec3 lo = layout_.local[layout_.body_offset[b]], hi = lo;
    for (int i = layout_.body_offset[b]; i < layout_.body_offset[b + 1]; ++i) {
      lo = lo.cwiseMin(layout_.local[i]);
      hi = hi.cwiseMax(layout_.local[i]);
    }
    body_centre_[b] = 0.5 * (lo + hi);
    for (int i = layout_.body_offset[b]; i < layout_.body_offset[b + 1]; ++i)
      body_radius_[b] = std::max(body_radius_[b],
                                 (layout_.local[i] - body_centre_[b]).norm() * (1.0 + 1e-12) + 1e-12);
  }
  body_reach_.assign(B, 0.0);
  for (int b = 0; b < B; ++b) {
    for (int i = layout_.body_offset[b]; i < layout_.body_offset[b + 1]; ++i)
      body_reach_[b] = std::max(body_reach_[b], layout_.local[i].norm() * (1.0 + 1e-12) + 1e-12);
  }
  candidates_rot_.assign(static_cast<size_t>(T) * B, Quat::Identity());
  candidates_pos_.assign(candidates_rot_.size(), Vec3::Zero());
  candidates_lower_.assign(candidates_rot_.size(), -std::numeric_limits<double>::infinity());
  candidates_pending_.assign(candidates_rot_.size(), 0);
  candidate_count_.assign(candidates_rot_.size(), 0);
  candidate_points_.assign(static_cast<size_t>(T) * layout_.num_points(), 0);
  const size_t num_world = static_cast<size_t>(T) * layout_.num_points();
  points_.pos.resize(num_world);
  points_.phi.resize(num_world);
  point_adjoints_.assign(num_world, Vec3::Zero());  // the sparse fold relies on zeros
}

Evaluation MotionProblem::evaluate(const MotionParams& params, MotionParams* gradient) {
  Evaluation result;
  result.losses = evaluate_terms(params, term_weight_, gradient);
  std::string bad;
  for (int i = 0; i < kNumLossTypes; ++i) {
    if (!std::isfinite(result.losses.values[i])) {
      bad += (bad.empty() ? "" : ", ") + std::string(loss_type_name(static_cast<LossType>(i))) +
             " (" + std::to_string(result.losses.values[i]) + ")";
    }
  }
  if (!bad.empty()) {
    result.error = "non-finite value of " + bad;
    return result;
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
      culprits +=
          (culprits.empty() ? "" : ", ") + std::string(loss_type_name(static_cast<LossType>(i)));
    }
  }
  if (culprits.empty()) culprits = "the forward-kinematics VJP";
  return "non-finite gradient from " + culprits;
}

void MotionProblem::body_ball(int t, int b, Vec3* centre, double* radius) const {
  const Vec3& p = states_.position(t, b);
  *centre = states_.rotation(t, b) * body_centre_[b] + p;
  // Slack for the different rounding of the world points and of the centre.
  *radius = body_radius_[b] + 1e-14 * p.cwiseAbs().maxCoeff();
}

void MotionProblem::query_culled(bool gradients, const MotionParams* fk_params) {
  const int T = num_frames();
  const int B = model_.num_bodies();
  const int P = layout_.num_points();
  const bool contact_on = enabled(LossType::kContact);
  const bool plant_on = enabled(LossType::kPlant);  // PLANT reads every point
  const double cull_tic = profiling_ ? now() : 0.0;
  const std::size_t slots = points_.pos.size();
  query_mask_.resize(slots);
  frame_queries_.resize(slots);
  bound_lower_.resize(slots);
  bound_upper_.resize(slots);
  const std::size_t query_slots = static_cast<std::size_t>(T) * kQuerySlotsPerFrame;
  query_pos_.resize(query_slots);
  query_phi_.resize(query_slots);
  if (gradients) query_grad_.resize(query_slots);
  query_hints_.resize(query_slots);
  frame_query_begin_.resize(T);
  frame_query_end_.resize(T);
  frame_kept_candidates_.resize(T);
  // Frame t's queried points, ascending, from slot t * P on: the marks of a frame decide its
  // queries alone, so no pass over the whole clip is needed between the two.
  auto mark_frame = [&](int t) {
    if (fk_params) forward_kinematics_frame(model_, *fk_params, t, states_);
    int n = t * P, kept = 0;
    for (int b = 0; b < B; ++b) {
      const int first = t * P + layout_.body_offset[b];
      const int count = layout_.count(b);
      if (count <= 0) continue;
      Vec3 centre;
      double radius;
      body_ball(t, b, &centre, &radius);
      constexpr double kInf = std::numeric_limits<double>::infinity();
      const bool contact = contact_on && source_.contacts[t * B + b] != 0.0;
      // A body proven clear without a contact label needs no point: its points are not
      // queried, and no term reads them unless a constraint (or PLANT) does.
      if (!contact &&
          ball_clear(*bound_, centre, radius, &ball_centre_[t * B + b], &ball_lower_[t * B + b])) {
        if (plant_on || point_constrained_[t * B + b]) place_body_points(t, b);
        std::fill_n(&points_.phi[first], count, kInf);
        continue;
      }
      if (contact && exact_sdf_ && keep_contact_candidates(t, b, &n)) {
        ++kept;
        continue;
      }
      if (contact && exact_sdf_) candidates_lower_[t * B + b] = -kInf;
      place_body_points(t, b);
      if (!mark_body_queries(*bound_, centre, radius, &points_.pos[first], count, contact,
                             exact_sdf_ ? &anchor_pos_[first] : nullptr,
                             exact_sdf_ ? &anchor_phi_[first] : nullptr, &bound_lower_[first],
                             &bound_upper_[first], &query_mask_[first])) {
        std::fill_n(&points_.phi[first], count, kInf);
        continue;
      }
      if (contact && exact_sdf_) candidates_pending_[t * B + b] = 1;
      for (int i = first; i < first + count; ++i) {
        if (query_mask_[i]) {
          frame_queries_[n++] = i;
        } else {
          points_.phi[i] = kInf;
        }
      }
    }
    frame_query_begin_[t] = t * P;
    frame_query_end_[t] = n;
    frame_kept_candidates_[t] = kept;
  };
  // Each point's answer is its own, so asking frame by frame changes no result.
  auto query_frame = [&](int t) {
    // The backend reads and writes contiguous arrays: frame t's queries go through its own
    // kQuerySlotsPerFrame slots, as many times as it takes.
    const std::size_t slot = static_cast<std::size_t>(t) * kQuerySlotsPerFrame;
    for (int from = frame_query_begin_[t]; from < frame_query_end_[t];
         from += kQuerySlotsPerFrame) {
      const int count = std::min(kQuerySlotsPerFrame, frame_query_end_[t] - from);
      for (int k = 0; k < count; ++k) {
        query_hints_[slot + k] = hint_cells_[frame_queries_[from + k]];
        query_pos_[slot + k] = points_.pos[frame_queries_[from + k]];
      }
      // The hint (the backend's last answer for this point) only speeds the search up.
      sdf_->query_with_hints(query_pos_.data() + slot, count, query_phi_.data() + slot,
                             gradients ? query_grad_.data() + slot : nullptr,
                             query_hints_.data() + slot);
      for (int k = 0; k < count; ++k) {
        const int i = frame_queries_[from + k];
        hint_cells_[i] = query_hints_[slot + k];
        if (exact_sdf_) {
          anchor_pos_[i] = query_pos_[slot + k];
          anchor_phi_[i] = query_phi_[slot + k];
        }
        points_.phi[i] = query_phi_[slot + k];
        if (gradients) points_.phi_grad[i] = query_grad_[slot + k];
      }
    }
    if (!exact_sdf_ || !contact_on) return;
    for (int b = 0; b < B; ++b) {
      if (candidates_pending_[t * B + b]) certify_contact_candidates(t, b);
    }
  };
  // Marking costs about 10 flops a point; a query near the terrain thousands, and frames
  // differ in how many they have: the loop's grain keeps several frames per thread's task.
  const double mark_work = 10.0 * P + (fk_params ? 1250.0 : 0.0);
  if (profiling_) {  // two loops, so that each can be timed
    for_each_index(T, mark_work, mark_frame);
    profile_.query_culling += now() - cull_tic;
    for_each_index(T, mark_work, query_frame);
  } else {
    for_each_index(T, mark_work, [&](int t) {
      mark_frame(t);
      query_frame(t);
    });
  }
  std::size_t total = 0, kept = 0;
  for (int t = 0; t < T; ++t) {
    total += frame_query_end_[t] - frame_query_begin_[t];
    kept += frame_kept_candidates_[t];
  }
  last_query_count_ = total;
  last_kept_candidate_bodies_ = kept;
}

// Of a contact-labelled body, CONTACT reads the first minimum of max(0, phi) over its points and
// PENETRATION the points with phi <= 0. A full marking (mark_body_queries) finds the points
// that may be either (the candidates); certify_contact_candidates then proves a lower bound L
// on phi at all the others, from their anchors. A rigid motion moves every point of the body
// by at most |p - p0| + 2 |vec(q q0*)| r (r: the farthest point from the body's origin), so
// while L minus that still exceeds the candidates' upper bound on the minimum, the others can
// be neither, and only the candidates need placing and querying. The others' phi stays +inf.
bool MotionProblem::keep_contact_candidates(int t, int b, int* n) {
  const int B = model_.num_bodies();
  const int tb = t * B + b;
  const double lower = candidates_lower_[tb];
  if (!(lower > -std::numeric_limits<double>::infinity())) return false;
  const Quat& q = states_.rotation(t, b);
  const Vec3& p = states_.position(t, b);
  const double turn = 2.0 * (q * candidates_rot_[tb].conjugate()).vec().norm();
  // Slack for the rounding of both placements, as for the body's ball.
  const double moved = (p - candidates_pos_[tb]).norm() + turn * body_reach_[b] + kAnchorMargin +
                       1e-14 * p.cwiseAbs().maxCoeff();
  const double others_above = lower - moved;  // phi > others_above at every non-candidate
  if (!(others_above > 0.0)) return false;
  const int first = t * layout_.num_points() + layout_.body_offset[b];
  const int* candidates = &candidate_points_[first];
  const int count = candidate_count_[tb];
  if (enabled(LossType::kPlant) || point_constrained_[tb]) {
    place_body_points(t, b);
  } else {
    place_body_points(t, b, candidates, count);
  }
  double u = std::numeric_limits<double>::infinity();
  double* from_anchor = &bound_upper_[first];  // |x - anchor| per candidate (marking scratch)
  for (int k = 0; k < count; ++k) {
    const int i = candidates[k];
    if (std::isnan(anchor_phi_[i])) return false;
    from_anchor[k] = (points_.pos[i] - anchor_pos_[i]).norm();
    u = std::min(u, std::max(0.0, anchor_phi_[i] + from_anchor[k] + kAnchorMargin));
  }
  if (!(others_above > u)) return false;
  // Of the candidates, this evaluation queries those that their own anchor cannot prove above
  // u (as a fresh marking would); the others are neither the minimum nor inside now, and
  // their phi is +inf.
  for (int k = 0; k < count; ++k) {
    const int i = candidates[k];
    if (anchor_phi_[i] - from_anchor[k] - kAnchorMargin > u) {
      points_.phi[i] = std::numeric_limits<double>::infinity();
    } else {
      frame_queries_[(*n)++] = i;
    }
  }
  return true;
}

// After a full marking's queries: the bound L of keep_contact_candidates, at this pose. Where a
// non-candidate's anchor cannot prove it above the minimum, the terrain's bound within a reach
// of the minimum plus kCandidateReach does (phi <= reach implies phi >= that bound).
void MotionProblem::certify_contact_candidates(int t, int b) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const int B = model_.num_bodies();
  const int tb = t * B + b;
  candidates_pending_[tb] = 0;
  const int first = t * layout_.num_points() + layout_.body_offset[b];
  const int end = first + layout_.count(b);
  double u = kInf;
  bool any = false;
  for (int i = first; i < end; ++i) {
    if (!query_mask_[i]) continue;
    any = true;
    u = std::min(u, std::max(0.0, points_.phi[i]));
  }
  if (!any || !(u < kInf)) return;
  const double reach = u + kCandidateReach;
  Vec3 centre;
  double radius;
  body_ball(t, b, &centre, &radius);
  double* terrain = &bound_lower_[first];
  bound_->lower_bounds_within_reach(centre, radius, reach, &points_.pos[first], end - first,
                                    terrain);
  double lower = kInf;
  for (int i = first; i < end; ++i) {
    if (query_mask_[i]) continue;
    double bound = std::min(terrain[i - first], reach);
    if (!std::isnan(anchor_phi_[i]))
      bound = std::max(bound,
                       anchor_phi_[i] - (points_.pos[i] - anchor_pos_[i]).norm() - kAnchorMargin);
    lower = std::min(lower, bound);
  }
  // Every point a candidate (the marking had no bound on the minimum, as before the first
  // queries): marking again is what narrows them down.
  if (!(lower < kInf)) return;
  int count = 0;  // the candidates, listed in the body's own slots (fewer than its points)
  for (int i = first; i < end; ++i) {
    if (query_mask_[i]) candidate_points_[first + count++] = i;
  }
  candidate_count_[tb] = count;
  candidates_rot_[tb] = states_.rotation(t, b);
  candidates_pos_[tb] = states_.position(t, b);
  candidates_lower_[tb] = lower;
}

void MotionProblem::fold_point_adjoints_dense(int t) {
  const int B = model_.num_bodies();
  const int P = layout_.num_points();
  // Fold point adjoints onto their bodies: dL/dp += g, world rotation adjoint += arm x g.
  for (int b = 0; b < B; ++b) {
    const int first = t * P + layout_.body_offset[b], end = first + layout_.count(b);
    // Most bodies get no point adjoint (culled, outside): an OR of the bit patterns
    // (vectorised) finds them, and adding their zeros would change no sum. Only the
    // sign bit of -0 is dropped; a NaN counts as non-zero.
    if (first == end) continue;
    const double* flat = point_adjoints_[first].data();
    std::uint64_t bits = 0;
    for (int k = 0; k < 3 * (end - first); ++k) {
      std::uint64_t v;
      std::memcpy(&v, flat + k, sizeof v);
      bits |= v;
    }
    if ((bits << 1) == 0) continue;
    const Vec3& p = states_.position(t, b);
    Vec3 dp = Vec3::Zero(), dr = Vec3::Zero();
    for (int i = first; i < end; ++i) {
      const Vec3& g = point_adjoints_[i];
      if (g.x() == 0.0 && g.y() == 0.0 && g.z() == 0.0) continue;
      dp += g;
      dr += (points_.pos[i] - p).cross(g);
    }
    body_adjoints_.pos[t * B + b] += dp;
    body_adjoints_.rot[t * B + b] += dr;
  }
}

// The dense fold's sums, in its order (ascending points, zeros skipped), over the points that
// can be non-zero; each is zeroed once read, so the next evaluation needs no fill.
void MotionProblem::fold_point_adjoints_sparse(int t) {
  const int B = model_.num_bodies();
  const int P = layout_.num_points();
  const int* queried = frame_queries_.data();
  int q = frame_query_begin_[t];
  const int q_end = frame_query_end_[t];
  int c = constraint_point_begin_.empty() ? 0 : constraint_point_begin_[t];
  const int c_end = constraint_point_begin_.empty() ? 0 : constraint_point_begin_[t + 1];
  for (int b = 0; b < B; ++b) {
    const int first = t * P + layout_.body_offset[b], end = first + layout_.count(b);
    if (first == end) continue;
    const Vec3& p = states_.position(t, b);
    Vec3 dp = Vec3::Zero(), dr = Vec3::Zero();
    bool any = false;
    auto take = [&](int i) {
      Vec3& g = point_adjoints_[i];
      if (g.x() == 0.0 && g.y() == 0.0 && g.z() == 0.0) return;
      dp += g;
      dr += (points_.pos[i] - p).cross(g);
      any = true;
      g.setZero();
    };
    take(first);
    int last = first;
    for (;;) {
      while (q < q_end && queried[q] <= last) ++q;
      while (c < c_end && constraint_points_[c] <= last) ++c;
      const int next =
          std::min(q < q_end ? queried[q] : end, c < c_end ? constraint_points_[c] : end);
      if (next >= end) break;
      take(next);
      last = next;
    }
    if (!any) continue;
    body_adjoints_.pos[t * B + b] += dp;
    body_adjoints_.rot[t * B + b] += dr;
  }
}

void MotionProblem::zero_frame_adjoints(int t) {
  const int B = model_.num_bodies();
  const auto first = static_cast<std::ptrdiff_t>(t) * B;
  std::fill_n(body_adjoints_.pos.begin() + first, B, Vec3::Zero());
  std::fill_n(body_adjoints_.rot.begin() + first, B, Vec3::Zero());
  if (!body_adjoints_.joint_rot.empty())
    std::fill_n(body_adjoints_.joint_rot.begin() + first, B, Vec3::Zero());
  direct_.root_pos.row(t).setZero();
  direct_.root_exp_map.row(t).setZero();
  direct_.joint_dof.row(t).setZero();
}

void MotionProblem::place_body_points(int t, int b, const int* only, int only_count) {
  const int P = layout_.num_points();
  // Scalars in registers (Eigen's 3 x 3 product reloads R around the stores), summed in
  // the order of Eigen's SSE2 product R * local + p, so results stay bit for bit.
  const Mat3 R = states_.rotation(t, b).toRotationMatrix();
  const Vec3& p = states_.position(t, b);
  const double r00 = R(0, 0), r01 = R(0, 1), r02 = R(0, 2), r10 = R(1, 0), r11 = R(1, 1),
               r12 = R(1, 2), r20 = R(2, 0), r21 = R(2, 1), r22 = R(2, 2);
  const double px = p.x(), py = p.y(), pz = p.z();
  const double* local = layout_.local.data()->data();
  double* world = points_.pos.data()->data() + 3 * static_cast<size_t>(t) * P;
  auto place = [&](int i) {
    const double lx = local[3 * i], ly = local[3 * i + 1], lz = local[3 * i + 2];
    world[3 * i] = ((r00 * lx + r01 * ly) + r02 * lz) + px;
    world[3 * i + 1] = ((r10 * lx + r11 * ly) + r12 * lz) + py;
    world[3 * i + 2] = (r20 * lx + (r21 * ly + r22 * lz)) + pz;
  };
  if (!only) {
    for (int i = layout_.body_offset[b]; i < layout_.body_offset[b + 1]; ++i) place(i);
  } else {
    for (int k = 0; k < only_count; ++k) place(only[k] - t * P);
  }
}

MotionProblem::~MotionProblem() = default;

void MotionProblem::set_distance_bound(const DistanceBound* bound) {
  bound_ = bound;
  std::fill(ball_lower_.begin(), ball_lower_.end(), -std::numeric_limits<double>::infinity());
  // Without culling every phi is written: the +inf that the kept candidates rely on is gone.
  std::fill(candidates_lower_.begin(), candidates_lower_.end(),
            -std::numeric_limits<double>::infinity());
  std::fill(candidates_pending_.begin(), candidates_pending_.end(), 0);
}

double MotionProblem::now() const {
  if (cpu_clock_) {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

LossValues MotionProblem::evaluate_terms(const MotionParams& params,
                                         const std::array<double, kNumLossTypes>& w,
                                         MotionParams* gradient) {
  const int T = num_frames();
  const int B = model_.num_bodies();
  const int P = layout_.num_points();
  if (params.num_frames() != T || params.joint_dof.cols() != model_.num_dofs() ||
      params.root_pos.cols() != 3 || params.root_exp_map.rows() != T ||
      params.root_exp_map.cols() != 3 || params.joint_dof.rows() != T) {
    throw std::invalid_argument("MotionProblem::evaluate: params have " +
                                std::to_string(params.num_frames()) + " frames and " +
                                std::to_string(params.joint_dof.cols()) + " dofs, expected " +
                                std::to_string(T) + " and " + std::to_string(model_.num_dofs()));
  }
  const bool want = gradient != nullptr;
  double tic = profiling_ ? now() : 0.0;
  // With culling, each frame's kinematics runs in the culling pass (one parallel loop, the
  // frame's data still in cache); profiling keeps it apart so that it can be timed.
  const bool fuse_kinematics = needs_points_ && bound_ && !profiling_;
  if (fuse_kinematics) {
    states_.resize(T, B);
  } else {
    forward_kinematics(model_, params, states_);
  }
  if (profiling_) profile_.forward_kinematics += (now() - tic);

  const bool sdf_gradients = want && (w[static_cast<int>(LossType::kPenetration)] != 0.0 ||
                                      w[static_cast<int>(LossType::kContact)] != 0.0);
  if (needs_points_) {
    if (profiling_) tic = now();
    // With culling, query_culled places each body's points when something reads them.
    if (!bound_) {
      for_each_index(T, 30.0 * P, [&](int t) {
        for (int b = 0; b < B; ++b) place_body_points(t, b);
      });
    }
    if (profiling_) profile_.world_points += (now() - tic);
    if (profiling_) tic = now();
    if (sdf_gradients) points_.phi_grad.resize(points_.pos.size());
    points_.query_index = nullptr;
    points_.frame_query_begin = nullptr;
    points_.frame_query_end = nullptr;
    if (bound_) {
      query_culled(sdf_gradients, fuse_kinematics ? &params : nullptr);
      points_.query_index = frame_queries_.data();
      points_.frame_query_begin = frame_query_begin_.data();
      points_.frame_query_end = frame_query_end_.data();
    } else {
      const int chunk_frames = std::max(1, 2048 / std::max(1, P));
      const int chunks = (T + chunk_frames - 1) / chunk_frames;
      for_each_index(chunks, 1e5, [&](int c) {
        const size_t first = static_cast<size_t>(c) * chunk_frames * P;
        const size_t count =
            static_cast<size_t>(std::min(T, (c + 1) * chunk_frames) - c * chunk_frames) * P;
        sdf_->query(points_.pos.data() + first, count, points_.phi.data() + first,
                    sdf_gradients ? points_.phi_grad.data() + first : nullptr);
      });
      last_query_count_ = points_.pos.size();
      last_kept_candidate_bodies_ = 0;
    }
    if (profiling_) profile_.sdf_query += (now() - tic);
  }

  if (want) {
    if (!point_adjoints_zero_)
      std::fill(point_adjoints_.begin(), point_adjoints_.end(), Vec3::Zero());
    point_adjoints_zero_ = false;
    if (direct_.num_frames() != T || direct_.joint_dof.cols() != model_.num_dofs()) {
      direct_ = MotionParams::zeros(T, model_.num_dofs());
      frame_adjoints_zero_ = false;
    }
    if (!frame_adjoints_zero_) {
      body_adjoints_.resize_and_zero(T, B);
      direct_.root_pos.setZero();
      direct_.root_exp_map.setZero();
      direct_.joint_dof.setZero();
    }
    frame_adjoints_zero_ = false;
  }
  TermAdjoints adjoints{body_adjoints_, point_adjoints_, direct_};
  const TermInputs inputs{model_,  source_, layout_,           constraints_,   params,
                          states_, points_, weights_.max_jerk, kink_smoothing_};
  std::array<TermAdjoints*, kNumLossTypes> term_adjoints{};
  for (int i = 0; i < kNumLossTypes; ++i) {
    // SLIDING reads SMOOTHNESS's velocity errors when SMOOTHNESS runs (before it, in term order).
    const bool shares_velocity =
        i == static_cast<int>(LossType::kSmoothness) ||
        (i == static_cast<int>(LossType::kSliding) && enabled(LossType::kSmoothness));
    term_scratch_[i].velocity = shares_velocity ? &velocity_errors_ : nullptr;
    term_adjoints[i] = (want && w[i] != 0.0) ? &adjoints : nullptr;
  }

  LossValues losses;
  if (profiling_) {  // each term's passes on their own, so that each term can be timed
    for (int i = 0; i < kNumLossTypes; ++i) {
      if (!enabled_[i]) continue;
      tic = now();
      losses.values[i] = run_term(*framed_term(static_cast<LossType>(i)), inputs, w[i],
                                  term_scratch_[i], term_adjoints[i]);
      profile_.terms[i] += (now() - tic);
    }
  } else {
    // Every term's frame pass in one loop; the gathers run with the reverse pass below.
    std::array<int, kNumLossTypes> count{};
    int most = 0;
    double work = 0.0;
    for (int i = 0; i < kNumLossTypes; ++i) {
      if (!enabled_[i]) continue;
      const FramedTerm& term = *framed_term(static_cast<LossType>(i));
      count[i] = term.prepare(inputs, term_scratch_[i], term_adjoints[i] != nullptr);
      if (count[i] <= 0) continue;
      most = std::max(most, count[i]);
      work += term.work(inputs);
    }
    for_each_index(most, work, [&](int t) {
      for (int i = 0; i < kNumLossTypes; ++i) {
        if (t >= count[i]) continue;
        term_scratch_[i].frame_sum[t] =
            framed_term(static_cast<LossType>(i))
                ->frame(inputs, w[i], term_scratch_[i], term_adjoints[i], t);
      }
    });
    for (int i = 0; i < kNumLossTypes; ++i) {
      if (count[i] > 0) losses.values[i] = sum_in_order(term_scratch_[i].frame_sum, count[i]);
      if (!(count[i] > 0 && term_adjoints[i] && framed_term(static_cast<LossType>(i))->gather))
        term_adjoints[i] = nullptr;  // nothing to gather
    }
  }
  double total = 0.0;
  for (int i = 0; i < kNumLossTypes; ++i) {
    if (enabled_[i]) total += w[i] * losses.values[i];
  }
  losses[LossType::kTotal] = total;

  if (want) {
    // With culling, only queried points (PENETRATION, CONTACT), constrained points
    // (BODY_CONSTRAINT) and each body's first point (CONTACT's minimum when nothing else is
    // below +inf) can have an adjoint; PLANT reaches every point.
    const bool sparse = points_.query_index && !enabled(LossType::kPlant);
    auto fold = [&](int t) {
      if (!needs_points_) return;
      if (sparse) {
        fold_point_adjoints_sparse(t);
      } else {
        fold_point_adjoints_dense(t);
      }
    };
    prepare_forward_kinematics_vjp(model_, params, states_, body_adjoints_, *gradient,
                                   fk_workspace_);
    auto backward = [&](int t) {
      forward_kinematics_vjp_frame(model_, params, states_, body_adjoints_, t, *gradient,
                                   fk_workspace_);
      gradient->root_pos.row(t) += direct_.root_pos.row(t);
      gradient->root_exp_map.row(t) += direct_.root_exp_map.row(t);
      gradient->joint_dof.row(t) += direct_.joint_dof.row(t);
    };
    // Each point read of the sparse fold is likely a cache miss on a long clip (the arrays
    // outgrow the cache): counted as 40 flops, so that long clips fold in parallel.
    const double fold_work =
        !needs_points_ ? 0.0
        : sparse
            ? 40.0 * (static_cast<double>(last_query_count_ + constraint_points_.size()) / T + B)
            : 12.0 * P;
    const double backward_work = 150.0 * B;
    if (profiling_) {  // two loops, so that each can be timed
      tic = now();
      for_each_index(T, fold_work, fold);
      profile_.point_adjoints += (now() - tic);
      tic = now();
      for_each_index(T, backward_work, backward);
      profile_.fk_vjp += (now() - tic);
    } else {
      // A frame's body adjoints are final once the terms' gathers and its points' fold have
      // added to them: one loop for the three.
      double gather_work = 0.0;
      for (int i = 0; i < kNumLossTypes; ++i)
        if (term_adjoints[i]) gather_work += 12.0 * B;
      for_each_index(T, gather_work + fold_work + backward_work, [&](int t) {
        for (int i = 0; i < kNumLossTypes; ++i) {
          if (term_adjoints[i])
            framed_term(static_cast<LossType>(i))->gather(inputs, term_scratch_[i], adjoints, t);
        }
        fold(t);
        backward(t);
        // Read for the last time: zeroed here, in parallel, instead of at the next start.
        zero_frame_adjoints(t);
      });
      frame_adjoints_zero_ = true;
    }
    if (needs_points_ && sparse) point_adjoints_zero_ = true;
  }
  if (profiling_) ++profile_.evaluations;
  return losses;
}

}  // namespace motionopt
