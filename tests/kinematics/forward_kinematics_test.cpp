#include "kinematics/forward_kinematics.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <random>

#include "kinematics/mjcf_loader.h"
#include "parc_case.h"

namespace motionopt {
namespace {

using testing::humanoid_path;
using testing::read_json;

double max_abs(const Quat& a, const Quat& b) {
  // Up to sign: q and -q are the same rotation.
  return std::min((a.coeffs() - b.coeffs()).cwiseAbs().maxCoeff(),
                  (a.coeffs() + b.coeffs()).cwiseAbs().maxCoeff());
}

class ParcCaseTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    const std::string dir = testing::shared_dir() + "/parc/cases/" + GetParam();
    motion_ = testing::motion_from_json(read_json(dir + "/input.json")["motion_data"]);
    reference_ = read_json(dir + "/reference.json");
  }
  Model model_ = load_mjcf(humanoid_path());
  MotionFrames motion_;
  nlohmann::json reference_;
};

void expect_matches_reference_fk(const Model& model, const BodyStates& states,
                                 const nlohmann::json& reference) {
  const auto& body_pos = reference["fk"]["body_pos"];
  const auto& body_rot = reference["fk"]["body_rot"];
  ASSERT_EQ(static_cast<int>(body_pos.size()), states.num_frames);
  ASSERT_EQ(reference["body_names"].size(), static_cast<size_t>(model.num_bodies()));
  for (int b = 0; b < model.num_bodies(); ++b)
    EXPECT_EQ(reference["body_names"][b].get<std::string>(), model.body(b).name);
  double worst_pos = 0.0, worst_rot = 0.0;
  for (int t = 0; t < states.num_frames; ++t) {
    for (int b = 0; b < model.num_bodies(); ++b) {
      worst_pos = std::max(
          worst_pos, (states.position(t, b) - testing::vec3(body_pos[t][b])).cwiseAbs().maxCoeff());
      worst_rot =
          std::max(worst_rot, max_abs(states.rotation(t, b), testing::quat_xyzw(body_rot[t][b])));
    }
  }
  EXPECT_LT(worst_pos, 1e-5);
  EXPECT_LT(worst_rot, 1e-5);
}

TEST_P(ParcCaseTest, ForwardKinematicsOfStoredRotationsMatchesParc) {
  BodyStates states;
  forward_kinematics(model_, motion_, states);
  expect_matches_reference_fk(model_, states, reference_);
}

TEST_P(ParcCaseTest, ForwardKinematicsOfDofsMatchesParc) {
  // PARC's FK runs on the dof vector (hinges lose any off-axis part of stored rotations).
  const MotionParams params = params_from_motion(model_, motion_);
  BodyStates states;
  forward_kinematics(model_, params, states);
  expect_matches_reference_fk(model_, states, reference_);
}

TEST_P(ParcCaseTest, KeepsHalfAngleSinesOnlyForExpMaps) {
  // From dofs: sin(angle / 2) of the root and of every spherical joint, for the VJP. From
  // stored quaternions there are none, and none is left from an earlier call.
  const MotionParams params = params_from_motion(model_, motion_);
  BodyStates states;
  forward_kinematics(model_, params, states);
  const int B = model_.num_bodies();
  int nonzero = 0;
  for (int t = 0; t < states.num_frames; ++t) {
    for (int b = 0; b < B; ++b) {
      const double s = states.half_angle_sin[t * B + b];
      const bool exp_map = b == 0 || model_.body(b).joint == JointType::kSpherical;
      if (exp_map) {
        const Quat& q = b == 0 ? states.rot[t * B] : states.joint_rot[t * B + b];
        EXPECT_NEAR(std::abs(s), q.vec().norm(), 1e-12) << "frame " << t << " body " << b;
      } else {
        EXPECT_EQ(s, 0.0) << "frame " << t << " body " << b;
      }
      nonzero += s != 0.0;
    }
  }
  EXPECT_GT(nonzero, states.num_frames);
  forward_kinematics(model_, motion_, states);
  for (double s : states.half_angle_sin) EXPECT_EQ(s, 0.0);
}

TEST_P(ParcCaseTest, JointDofsMatchParc) {
  const MotionParams params = params_from_motion(model_, motion_);
  const auto& joint_dof = reference_["joint_dof"];
  ASSERT_EQ(static_cast<int>(joint_dof.size()), params.num_frames());
  ASSERT_EQ(model_.num_dofs(), 28);
  double worst = 0.0;
  for (int t = 0; t < params.num_frames(); ++t)
    for (int d = 0; d < model_.num_dofs(); ++d)
      worst = std::max(worst, std::abs(params.joint_dof(t, d) - joint_dof[t][d].get<double>()));
  EXPECT_LT(worst, 1e-5);
}

INSTANTIATE_TEST_SUITE_P(Parc, ParcCaseTest, ::testing::ValuesIn(testing::parc_case_names()));

MotionParams random_params(const Model& model, int frames, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  MotionParams params = MotionParams::zeros(frames, model.num_dofs());
  for (int t = 0; t < frames; ++t) {
    for (int k = 0; k < 3; ++k) {
      params.root_pos(t, k) = u(rng);
      params.root_exp_map(t, k) = u(rng);
    }
    for (int d = 0; d < model.num_dofs(); ++d) params.joint_dof(t, d) = u(rng);
  }
  return params;
}

TEST(ForwardKinematics, ChainRuleHoldsForEveryBody) {
  // p_j = p_i + R_i t_j and R_j = R_i L_j J_j, checked body by body against the SPEC.
  const Model model = load_mjcf(humanoid_path());
  const MotionParams params = random_params(model, 3, 7);
  BodyStates states;
  forward_kinematics(model, params, states);
  for (int t = 0; t < 3; ++t) {
    EXPECT_TRUE(
        states.rotation(t, 0).isApprox(quat_from_exp_map(params.root_exp_map.row(t).transpose())));
    for (int j = 1; j < model.num_bodies(); ++j) {
      const Body& body = model.body(j);
      const Quat joint =
          joint_rotation_from_dofs(body, params.joint_dof.row(t).data() + body.dof_offset);
      const Quat expected_rot = states.rotation(t, body.parent) * body.local_rot * joint;
      const Vec3 expected_pos =
          states.position(t, body.parent) + states.rotation(t, body.parent) * body.local_pos;
      EXPECT_LT(max_abs(states.rotation(t, j), expected_rot), 1e-12) << body.name;
      EXPECT_LT((states.position(t, j) - expected_pos).norm(), 1e-12) << body.name;
    }
  }
}

TEST(ForwardKinematics, BitIdenticalForOneAndTwoThreads) {
  const Model model = load_mjcf(humanoid_path());
  const MotionParams params = random_params(model, 257, 11);
  BodyAdjoints adjoints;
  adjoints.resize_and_zero(params.num_frames(), model.num_bodies());
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (size_t i = 0; i < adjoints.pos.size(); ++i) {
    adjoints.pos[i] = Vec3(n(rng), n(rng), n(rng));
    adjoints.rot[i] = Vec3(n(rng), n(rng), n(rng));
  }
  auto run = [&](int threads, BodyStates& states, MotionParams& grad) {
    tbb::global_control control(tbb::global_control::max_allowed_parallelism, threads);
    forward_kinematics(model, params, states);
    forward_kinematics_vjp(model, params, states, adjoints, grad);
  };
  BodyStates s1, s2;
  MotionParams g1, g2;
  run(1, s1, g1);
  run(2, s2, g2);
  for (size_t i = 0; i < s1.pos.size(); ++i) {
    ASSERT_EQ(s1.pos[i], s2.pos[i]);
    ASSERT_EQ(s1.rot[i].coeffs(), s2.rot[i].coeffs());
  }
  EXPECT_EQ(g1.root_pos, g2.root_pos);
  EXPECT_EQ(g1.root_exp_map, g2.root_exp_map);
  EXPECT_EQ(g1.joint_dof, g2.joint_dof);
  EXPECT_GT(g1.joint_dof.cwiseAbs().maxCoeff(), 0.0);
}

TEST(ForwardKinematics, RejectsParamsOfTheWrongWidth) {
  const Model model = load_mjcf(humanoid_path());
  MotionParams params = MotionParams::zeros(2, model.num_dofs() - 1);
  BodyStates states;
  EXPECT_THROW(forward_kinematics(model, params, states), std::invalid_argument);
}

}  // namespace
}  // namespace motionopt
