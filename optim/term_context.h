// What every loss term reads during one evaluation, and where it adds its adjoints.
//
// Terms are FramedTerm passes (optim/framed_term.h) giving the UNWEIGHTED value and adding
// weight * d(value) to the adjoints. Per-frame partial sums go into an array that is then
// summed in frame order, and every adjoint entry is written by exactly one task (couplings
// between frames are gathered, not scattered), so results are bit-identical for any thread
// count.
#pragma once

#include <vector>

#include "kinematics/forward_kinematics.h"
#include "optim/body_point_layout.h"
#include "optim/resolved_constraints.h"

namespace motionopt {

// PLANT's fixed data (contact_model: plant), built once from the source (optim/plant_term.h).
// Empty vectors: PLANT is 0.
struct PlantData {
  std::vector<double> pair_weight;   // (T-1) * B: m_tb of the step target
  std::vector<double> frame_weight;  // T * B: m_tb of the anchor target
  std::vector<Vec3> anchor;          // T * P: anchor target, the point's anchor in frame t's run
  double huber_scale = 0.03;
};

// The source motion, fixed for a whole optimization (PARC rebuilds it from the params, so
// do we: source rotations are the params' rotations, not the file's quaternions).
struct SourceMotion {
  MotionParams params;
  BodyStates states;
  std::vector<Vec3> body_vel;        // (T-1) * B: p^_{t+1,b} - p^_tb
  std::vector<double> body_rot_vel;  // (T-1) * B: angle(R^_tb, R^_{t+1,b})
  std::vector<double> contacts;      // T * B, c_tb (zeros when the motion has no labels)
  PlantData plant;                   // empty unless contact_model plant
  double fps = 30.0;
};

// World sample points of the current iterate and the terrain's answer for them (T * P).
struct WorldPoints {
  std::vector<Vec3> pos;
  std::vector<double> phi;     // signed distance, negative inside the terrain
  std::vector<Vec3> phi_grad;  // d phi / d x (only filled when a gradient is wanted)
  // With query culling: the points sent to the SDF, frame t's in ascending order at
  // [frame_query_begin[t], frame_query_end[t]) of query_index; every other point has
  // phi = +inf. Null when every point was queried.
  const int* query_index = nullptr;
  const int* frame_query_begin = nullptr;
  const int* frame_query_end = nullptr;
};

struct TermInputs {
  const Model& model;
  const SourceMotion& source;
  const BodyPointLayout& layout;
  const ResolvedConstraints& constraints;
  const MotionParams& params;
  const BodyStates& states;
  const WorldPoints& points;
  double max_jerk = 0.0;
  // Width (m) of the rounded kinks of JERK's hinge and PENETRATION's and CONTACT's clamps
  // (optim/soft_hinge.h); 0: PARC's exact terms.
  double kink_smoothing = 0.0;
};

struct TermAdjoints {
  BodyAdjoints& body;        // on body positions, world-frame rotations, joint rotations
  std::vector<Vec3>& point;  // T * P, on world sample points
  MotionParams& params;      // direct, added after the FK VJP
};

// Per velocity index (t * B + b), as SMOOTHNESS computes them for every body, for SLIDING in
// the same evaluation: the position velocity's error against the source, the rotation
// velocity's (angle) error, and that angle's gradient axis.
struct VelocityErrors {
  std::vector<Vec3> position;
  std::vector<double> angle;
  std::vector<Vec3> angle_axis;
};

// One term's reused buffers, sized by its prepare pass (optim/framed_term.h).
struct TermScratch {
  std::vector<double> frame_sum;  // per frame index
  std::vector<Vec3> vec_coef;     // per velocity / jerk index (or entry): position coefficient
  std::vector<Vec3> rot_coef;     // per velocity index (or entry): rotation coefficient
  std::vector<double> scalar_coef;
  // SMOOTHNESS fills it; SLIDING reads it, set only where the evaluator runs SMOOTHNESS's pass
  // at each index first (term order), in the same evaluation. Null: not shared.
  VelocityErrors* velocity = nullptr;
};

}  // namespace motionopt
