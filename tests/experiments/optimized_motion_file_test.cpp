#include "experiments/app/optimized_motion_file.h"

#include <gtest/gtest.h>

namespace motionopt {
namespace {

MotionFrames frames_at(double fps, int n) {
  MotionFrames m;
  m.fps = fps;
  m.root_pos.assign(n, Vec3(0, 0, 1));
  m.root_rot.assign(n, Quat::Identity());
  m.joint_rot.assign(n, {});
  m.contacts.assign(n, {});
  return m;
}

TEST(OptimizedMotionFileTest, TheInputWithTheOptimizedFramesAtFpsFloorDividedByTheStride) {
  MotionFile input;
  input.motion = frames_at(30.0, 9);
  input.exact_frames.emplace();
  input.has_body_constraints = true;
  input.body_constraints = {{BodyConstraint{0, 8, Vec3(1, 2, 3)}}};
  const MotionFrames optimized = frames_at(30.0, 3);
  const MotionFile strided = optimized_motion_file(input, optimized, {}, 4);
  EXPECT_EQ(strided.motion.num_frames(), 3);
  EXPECT_EQ(strided.motion.fps, 7.0);  // PARC: 30 // 4
  EXPECT_FALSE(strided.has_body_constraints);
  EXPECT_TRUE(strided.body_constraints.empty());
  EXPECT_FALSE(strided.exact_frames.has_value());

  const BodyConstraints constraints = {{BodyConstraint{0, 2, Vec3(1, 2, 3)}}};
  const MotionFile same_rate = optimized_motion_file(input, optimized, constraints, 1);
  EXPECT_EQ(same_rate.motion.fps, 30.0);
  EXPECT_TRUE(same_rate.has_body_constraints);
  EXPECT_EQ(same_rate.body_constraints[0][0].end_frame, 2);
}

}  // namespace
}  // namespace motionopt
