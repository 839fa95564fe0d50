// Body constraints resolved against the character's geoms (SPEC term 8): a sphere as first
// geom gives a centre-distance rule, a box gives the sole-points rule, a constraint carrying
// its own sole (ours) the per-point sole rule; anything else is dropped (and then masks
// nothing). Also the sliding mask the kept constraints imply.
#pragma once

#include <vector>

#include "kinematics/body_constraint.h"
#include "kinematics/model.h"
#include "optim/body_point_layout.h"

namespace motionopt {

// PARC hard-codes the first 18 points of a box body as its sole.
inline constexpr int kBoxSolePoints = 18;
inline constexpr double kBoxRadiusScale = 1.25;

struct ResolvedConstraint {
  enum class Kind { kSphere, kBox, kSole };
  Kind kind = Kind::kSphere;
  int body = 0;
  int start_frame = 0;  // clipped to [0, T-1]
  int end_frame = 0;    // inclusive, clipped; empty when end < start
  Vec3 point = Vec3::Zero();
  double radius = 0.0;         // sphere radius, or 1.25 |box half sizes|
  Vec3 offset = Vec3::Zero();  // sphere centre in the body frame
  int num_sole_points = 0;     // box: min(18, points of the body)
  // kSole (ours): layout indices of the sole points and their world targets; radius is the
  // constraint's sole_radius. Term: sum_p max(0, |x_tp - target_p| - radius), as the box's.
  std::vector<int> sole_layout_points;
  std::vector<Vec3> sole_targets;
};

struct ResolvedConstraints {
  std::vector<ResolvedConstraint> entries;
  // Entries covering frame t: by_frame[frame_begin[t] .. frame_begin[t+1]) (indices into
  // entries, in entry order).
  std::vector<int> frame_begin;
  std::vector<int> by_frame;
  // (T-1) * B, velocity index major: 1 where SLIDING is zeroed for body b (index t*B+b).
  std::vector<unsigned char> sliding_mask;
  // Bodies that have constraints but no rule for them (first geom neither sphere nor box and
  // no sole given, or no geoms): those constraints are dropped, as PARC drops them.
  std::vector<int> unruled_bodies;
};

// Throws std::invalid_argument when constraints.size() is neither 0 nor num_bodies, or a sole
// names a point the body does not have.
ResolvedConstraints resolve_body_constraints(const Model& model, const BodyConstraints& constraints,
                                             const BodyPointLayout& layout, int num_frames);

}  // namespace motionopt
