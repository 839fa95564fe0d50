// PARC's frame_stride: which frames stay, and where constraint runs land afterwards.
#include <gtest/gtest.h>

#include "experiments/app/clip_input.h"

namespace motionopt {
namespace {

MotionFrames numbered_frames(int count) {
  MotionFrames m;
  for (int t = 0; t < count; ++t) {
    m.root_pos.push_back(Vec3(t, 0, 0));
    m.root_rot.push_back(Quat::Identity());
    m.joint_rot.push_back({Quat::Identity()});
    m.contacts.push_back({static_cast<double>(t % 2), 1.0});
  }
  return m;
}

TEST(FrameStride, KeepsEverySthFrameAndItsContacts) {
  MotionFrames m = numbered_frames(10);
  BodyConstraints none(2);
  apply_frame_stride(3, m, none);
  ASSERT_EQ(m.num_frames(), 4);  // 0, 3, 6, 9
  ASSERT_EQ(m.contacts.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(m.root_pos[k].x(), 3.0 * k);
    EXPECT_EQ(m.contacts[k][0], (3 * k) % 2);
  }
}

TEST(FrameStride, ConstraintStartsRoundUpAndEndsRoundDown) {
  MotionFrames m = numbered_frames(10);
  BodyConstraints c(2);
  c[0] = {{1, 7, Vec3(1, 2, 3)}, {9, 9, Vec3::Zero()}};
  c[1] = {{0, 2, Vec3::Zero()}, {3, 8, Vec3::Zero()}};
  apply_frame_stride(3, m, c);
  // ceil(1/3) = 1 .. floor(7/3) = 2; 9/3 = 3 exactly.
  EXPECT_EQ(c[0][0].start_frame, 1);
  EXPECT_EQ(c[0][0].end_frame, 2);
  EXPECT_EQ(c[0][0].point, Vec3(1, 2, 3));
  EXPECT_EQ(c[0][1].start_frame, 3);
  EXPECT_EQ(c[0][1].end_frame, 3);
  EXPECT_EQ(c[1][0].start_frame, 0);
  EXPECT_EQ(c[1][0].end_frame, 0);
  EXPECT_EQ(c[1][1].start_frame, 1);
  EXPECT_EQ(c[1][1].end_frame, 2);
}

TEST(FrameStride, StrideOneChangesNothing) {
  MotionFrames m = numbered_frames(5);
  BodyConstraints c(2);
  c[0] = {{1, 3, Vec3::Zero()}};
  apply_frame_stride(1, m, c);
  EXPECT_EQ(m.num_frames(), 5);
  EXPECT_EQ(c[0][0].start_frame, 1);
  EXPECT_EQ(c[0][0].end_frame, 3);
}

}  // namespace
}  // namespace motionopt
