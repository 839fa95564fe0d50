#include "kinematics/motion.h"

#include <gtest/gtest.h>

#include <random>

#include "kinematics/mjcf_loader.h"
#include "parc_case.h"

namespace motionopt {
namespace {

constexpr double kPi = 3.14159265358979323846;

class MotionTest : public ::testing::Test {
 protected:
  // Dofs inside the ranges where the conversions are one-to-one (exp maps below pi, hinges
  // in (-pi, pi)).
  MotionParams random_params(int frames, unsigned seed) const {
    std::mt19937 rng(seed);
    std::normal_distribution<double> n(0.0, 1.0);
    std::uniform_real_distribution<double> angle(-3.0, 3.0);
    auto exp_map = [&]() {
      return Vec3(Vec3(n(rng), n(rng), n(rng)).normalized() * std::abs(angle(rng)));
    };
    MotionParams p = MotionParams::zeros(frames, model_.num_dofs());
    for (int t = 0; t < frames; ++t) {
      p.root_pos.row(t) = Vec3(n(rng), n(rng), n(rng)).transpose();
      p.root_exp_map.row(t) = exp_map().transpose();
      for (const Body& b : model_.bodies()) {
        if (b.joint == JointType::kHinge) p.joint_dof(t, b.dof_offset) = angle(rng);
        if (b.joint == JointType::kSpherical)
          p.joint_dof.row(t).segment<3>(b.dof_offset) = exp_map().transpose();
      }
    }
    return p;
  }
  Model model_ = load_mjcf(testing::humanoid_path());
};

TEST_F(MotionTest, ParamsRoundTripThroughMotionFrames) {
  const MotionParams params = random_params(20, 1);
  MotionFrames like;
  like.fps = 60.0;
  like.loop_mode = LoopMode::kWrap;
  like.contacts.assign(20, std::vector<double>(model_.num_bodies(), 0.25));
  const MotionFrames motion = motion_from_params(model_, params, like);
  EXPECT_EQ(motion.num_frames(), 20);
  EXPECT_EQ(motion.fps, 60.0);
  EXPECT_EQ(motion.loop_mode, LoopMode::kWrap);
  EXPECT_EQ(motion.contacts, like.contacts);
  ASSERT_EQ(motion.joint_rot[0].size(), 14u);
  // Fixed bodies (the hands) get the identity.
  EXPECT_EQ(motion.joint_rot[3][model_.require_body("right_hand") - 1].coeffs(),
            Quat::Identity().coeffs());
  const MotionParams back = params_from_motion(model_, motion);
  EXPECT_LT((back.root_pos - params.root_pos).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((back.root_exp_map - params.root_exp_map).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((back.joint_dof - params.joint_dof).cwiseAbs().maxCoeff(), 1e-12);
}

TEST_F(MotionTest, JointRotationFromDofsPerJointType) {
  const Body& elbow = model_.body(model_.require_body("right_lower_arm"));
  const double theta = 0.7;
  EXPECT_LT(joint_rotation_from_dofs(elbow, &theta)
                .angularDistance(Quat(Eigen::AngleAxisd(0.7, Vec3::UnitZ()))),
            1e-15);
  const Body& torso = model_.body(model_.require_body("torso"));
  const double omega[3] = {0.0, 4.0, 0.0};  // wraps to 4 - 2 pi about y
  const Quat q = joint_rotation_from_dofs(torso, omega);
  EXPECT_LT(q.angularDistance(Quat(Eigen::AngleAxisd(4.0, Vec3::UnitY()))), 1e-12);
  double back[3];
  dofs_from_joint_rotation(torso, q, back);
  EXPECT_NEAR(back[1], 4.0 - 2 * kPi, 1e-12);
  const Body& hand = model_.body(model_.require_body("left_hand"));
  EXPECT_EQ(joint_rotation_from_dofs(hand, nullptr).coeffs(), Quat::Identity().coeffs());
}

TEST_F(MotionTest, HingeDofDropsOffAxisParts) {
  // A stored rotation that is not about the hinge axis: the dof is its signed axis-angle.
  const Body& knee = model_.body(model_.require_body("left_shin"));  // axis y
  const Quat stored(Eigen::AngleAxisd(0.5, Vec3(0.0, -0.8, 0.6)));
  double theta;
  dofs_from_joint_rotation(knee, stored, &theta);
  EXPECT_NEAR(theta, -0.5, 1e-14);
}

TEST_F(MotionTest, ValidateNamesWhatAndField) {
  MotionFrames motion = motion_from_params(model_, random_params(3, 2), MotionFrames());
  EXPECT_NO_THROW(validate_motion(model_, motion, "input.pkl"));
  auto expect_error = [&](MotionFrames m, const std::string& field, const std::string& detail) {
    try {
      validate_motion(model_, m, "input.pkl");
      ADD_FAILURE() << "accepted, expected an error on " << field;
    } catch (const std::invalid_argument& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind("input.pkl: " + field, 0), 0u) << message;
      EXPECT_NE(message.find(detail), std::string::npos) << message;
    }
  };
  MotionFrames m = motion;
  m.joint_rot[1].pop_back();
  expect_error(m, "joint_rot", "expected 14 rotations");
  m = motion;
  m.root_rot.pop_back();
  expect_error(m, "root_rot", "expected 3 frames");
  m = motion;
  m.contacts.assign(3, std::vector<double>(4, 0.0));
  expect_error(m, "contacts", "expected 15 values");
  m = motion;
  m.fps = 0.0;
  expect_error(m, "fps", "positive");
  m = motion;
  m.root_pos[2].x() = std::nan("");
  expect_error(m, "root_pos", "frame 2");
  m = motion;
  m.joint_rot[0][5] = Quat(0, 0, 0, 0);
  expect_error(m, "joint_rot", "frame 0");
}

TEST_F(MotionTest, ParamsFromParcMotionKeepRootPositions) {
  const MotionFrames motion = testing::motion_from_json(
      testing::read_json(testing::shared_dir() + "/parc/cases/sfu/input.json")["motion_data"]);
  const MotionParams params = params_from_motion(model_, motion);
  ASSERT_EQ(params.num_frames(), motion.num_frames());
  for (int t = 0; t < params.num_frames(); ++t) {
    EXPECT_EQ(Vec3(params.root_pos.row(t).transpose()), motion.root_pos[t]);
    EXPECT_LT(quat_from_exp_map(params.root_exp_map.row(t).transpose())
                  .angularDistance(motion.root_rot[t].normalized()),
              1e-6);
  }
}

}  // namespace
}  // namespace motionopt
