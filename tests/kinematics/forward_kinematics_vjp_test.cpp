#include <gtest/gtest.h>

#include <random>

#include "kinematics/forward_kinematics.h"
#include "kinematics/mjcf_loader.h"
#include "parc_case.h"
#include "tests/common/finite_difference.h"

namespace motionopt {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A random scalar of the FK output: a linear functional of positions, weighted angles to
// random target rotations, and dot products of rotated body vectors with random vectors.
// With `joint_angles`, also weighted angles of the joint rotations to random targets (as
// JOINT_ROT), whose adjoints go in BodyAdjoints::joint_rot.
struct RandomFunctional {
  std::vector<Vec3> pos_weight, body_vector, world_vector;
  std::vector<Quat> target, joint_target;
  std::vector<double> angle_weight, joint_weight;

  RandomFunctional(int frames, int bodies, unsigned seed, bool joint_angles = false) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> n(0.0, 1.0);
    for (int i = 0; i < frames * bodies; ++i) {
      pos_weight.emplace_back(n(rng), n(rng), n(rng));
      body_vector.emplace_back(n(rng), n(rng), n(rng));
      world_vector.emplace_back(n(rng), n(rng), n(rng));
      target.push_back(Quat(n(rng), n(rng), n(rng), n(rng)).normalized());
      angle_weight.push_back(n(rng));
    }
    for (int i = 0; joint_angles && i < frames * bodies; ++i) {
      joint_target.push_back(Quat(n(rng), n(rng), n(rng), n(rng)).normalized());
      joint_weight.push_back(n(rng));
    }
  }

  double value(const BodyStates& s) const {
    double sum = 0.0;
    for (size_t i = 0; i < s.pos.size(); ++i) {
      sum += pos_weight[i].dot(s.pos[i]);
      sum += angle_weight[i] * angle_between(target[i], s.rot[i]);
      sum += (s.rot[i] * body_vector[i]).dot(world_vector[i]);
      // The root's and fixed joints' rotations are constants: the pass must ignore them.
      if (!joint_target.empty())
        sum += joint_weight[i] * angle_between(joint_target[i], s.joint_rot[i]);
    }
    return sum;
  }

  BodyAdjoints adjoints(const BodyStates& s) const {
    BodyAdjoints a;
    a.resize_and_zero(s.num_frames, s.num_bodies);
    for (size_t i = 0; i < s.pos.size(); ++i) {
      a.pos[i] = pos_weight[i];
      // d/d delta of (exp(delta) R u) . w = (R u) x w.
      a.rot[i] = angle_weight[i] * angle_between_grad_b(target[i], s.rot[i]) +
                 (s.rot[i] * body_vector[i]).cross(world_vector[i]);
      // The angle's gradient is for J' = exp(eps) J; the adjoint is for J' = J exp(eps).
      if (!joint_target.empty())
        a.joint_rot[i] = s.joint_rot[i].conjugate() *
                         (joint_weight[i] * angle_between_grad_b(joint_target[i], s.joint_rot[i]));
    }
    return a;
  }
};

class VjpTest : public ::testing::Test {
 protected:
  static constexpr int kFrames = 3;

  Eigen::VectorXd pack(const MotionParams& p) const {
    const int d = model_.num_dofs();
    Eigen::VectorXd x(kFrames * (6 + d));
    for (int t = 0; t < kFrames; ++t) {
      x.segment<3>(3 * t) = p.root_pos.row(t).transpose();
      x.segment<3>(3 * kFrames + 3 * t) = p.root_exp_map.row(t).transpose();
      x.segment(6 * kFrames + d * t, d) = p.joint_dof.row(t).transpose();
    }
    return x;
  }
  MotionParams unpack(const Eigen::VectorXd& x) const {
    const int d = model_.num_dofs();
    MotionParams p = MotionParams::zeros(kFrames, d);
    for (int t = 0; t < kFrames; ++t) {
      p.root_pos.row(t) = x.segment<3>(3 * t).transpose();
      p.root_exp_map.row(t) = x.segment<3>(3 * kFrames + 3 * t).transpose();
      p.joint_dof.row(t) = x.segment(6 * kFrames + d * t, d).transpose();
    }
    return p;
  }
  std::string name_of(Eigen::Index i) const {
    const int d = model_.num_dofs();
    if (i < 3 * kFrames)
      return "root_pos[" + std::to_string(i / 3) + "][" + std::to_string(i % 3) + "]";
    if (i < 6 * kFrames) {
      const int k = static_cast<int>(i) - 3 * kFrames;
      return "root_exp_map[" + std::to_string(k / 3) + "][" + std::to_string(k % 3) + "]";
    }
    const int k = static_cast<int>(i) - 6 * kFrames;
    const int dof = k % d;
    std::string body;
    for (const Body& b : model_.bodies())
      if (b.num_dofs > 0 && dof >= b.dof_offset && dof < b.dof_offset + b.num_dofs) body = b.name;
    return "joint_dof[" + std::to_string(k / d) + "][" + std::to_string(dof) + "] (" + body + ")";
  }

  // Random pose; exp maps (root and spherical) get norms drawn from `norm`.
  MotionParams random_pose(unsigned seed, const std::function<double(std::mt19937&)>& norm) const {
    std::mt19937 rng(seed);
    std::normal_distribution<double> n(0.0, 1.0);
    std::uniform_real_distribution<double> hinge(-2.5, 2.5);
    auto exp_map = [&]() {
      const Vec3 direction = Vec3(n(rng), n(rng), n(rng)).normalized();
      return Vec3(direction * norm(rng));
    };
    MotionParams p = MotionParams::zeros(kFrames, model_.num_dofs());
    for (int t = 0; t < kFrames; ++t) {
      p.root_pos.row(t) = Vec3(n(rng), n(rng), 1.0 + n(rng)).transpose();
      p.root_exp_map.row(t) = exp_map().transpose();
      for (const Body& b : model_.bodies()) {
        if (b.joint == JointType::kHinge) p.joint_dof(t, b.dof_offset) = hinge(rng);
        if (b.joint == JointType::kSpherical)
          p.joint_dof.row(t).segment<3>(b.dof_offset) = exp_map().transpose();
      }
    }
    return p;
  }

  double loss(const RandomFunctional& f, const Eigen::VectorXd& x) const {
    BodyStates states;
    forward_kinematics(model_, unpack(x), states);
    return f.value(states);
  }
  Eigen::VectorXd gradient(const RandomFunctional& f, const MotionParams& p) const {
    BodyStates states;
    forward_kinematics(model_, p, states);
    MotionParams grad;
    forward_kinematics_vjp(model_, p, states, f.adjoints(states), grad);
    return pack(grad);
  }

  void check(const MotionParams& p, unsigned seed, double step, bool joint_angles = false) const {
    const RandomFunctional f(kFrames, model_.num_bodies(), seed, joint_angles);
    testing::FiniteDifferenceOptions options;
    options.step = step;
    EXPECT_TRUE(testing::check_gradient([&](const Eigen::VectorXd& x) { return loss(f, x); },
                                        pack(p), gradient(f, p), options,
                                        [&](Eigen::Index i) { return name_of(i); }));
  }

  Model model_ = load_mjcf(testing::humanoid_path());
};

TEST_F(VjpTest, MatchesFiniteDifferencesForRandomPoses) {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    SCOPED_TRACE(seed);
    const MotionParams p = random_pose(seed, [](std::mt19937& rng) {
      return std::uniform_real_distribution<double>(0.2, 3.0)(rng);
    });
    check(p, 100 + seed, 1e-5);
  }
}

TEST_F(VjpTest, MatchesFiniteDifferencesNearTheIdentity) {
  for (double radius : {1e-3, 1e-4}) {
    SCOPED_TRACE(radius);
    const MotionParams p = random_pose(7, [radius](std::mt19937&) { return radius; });
    check(p, 17, radius * 1e-2);
  }
}

TEST_F(VjpTest, MatchesFiniteDifferencesNearPiAndAcrossTheWrap) {
  for (double radius : {kPi - 1e-3, kPi + 1e-3, 2 * kPi - 1e-2, 2.5 * kPi}) {
    SCOPED_TRACE(radius);
    const MotionParams p = random_pose(9, [radius](std::mt19937&) { return radius; });
    check(p, 19, 1e-5);
  }
}

TEST_F(VjpTest, MatchesFiniteDifferencesWithJointRotationAdjoints) {
  for (unsigned seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE(seed);
    const MotionParams p = random_pose(seed, [](std::mt19937& rng) {
      return std::uniform_real_distribution<double>(0.2, 3.0)(rng);
    });
    check(p, 200 + seed, 1e-5, true);
  }
  const MotionParams near_pi = random_pose(9, [](std::mt19937&) { return kPi - 1e-3; });
  check(near_pi, 29, 1e-5, true);
}

TEST_F(VjpTest, RejectsJointAdjointsOfTheWrongSize) {
  const MotionParams p = random_pose(5, [](std::mt19937&) { return 1.0; });
  const RandomFunctional f(kFrames, model_.num_bodies(), 5, true);
  BodyStates states;
  forward_kinematics(model_, p, states);
  BodyAdjoints adjoints = f.adjoints(states);
  adjoints.joint_rot.pop_back();
  MotionParams grad;
  EXPECT_THROW(forward_kinematics_vjp(model_, p, states, adjoints, grad), std::invalid_argument);
}

TEST_F(VjpTest, ExpMapGradientIsZeroInsideTheIdentityCutOff) {
  // |omega| <= 1e-5, or a wrapped angle that small (|omega| near 2 pi): PARC's quaternion is
  // the constant identity there, so PyTorch's gradient is zero. Check the root and one
  // spherical joint.
  const int torso = model_.require_body("torso");
  const int dof = model_.body(torso).dof_offset;
  for (double radius : {5e-6, 2 * kPi + 3e-6}) {
    SCOPED_TRACE(radius);
    MotionParams p = random_pose(3, [](std::mt19937&) { return 1.0; });
    p.root_exp_map.row(1) = Vec3(0.6, -0.48, 0.64).transpose() * radius;
    p.joint_dof.row(1).segment<3>(dof) = Vec3(0.0, 0.8, -0.6).transpose() * radius;
    const RandomFunctional f(kFrames, model_.num_bodies(), 23);
    const Eigen::VectorXd x = pack(p);
    const Eigen::VectorXd g = gradient(f, p);
    std::vector<Eigen::Index> flat;
    for (int k = 0; k < 3; ++k) {
      flat.push_back(3 * kFrames + 3 + k);
      flat.push_back(6 * kFrames + model_.num_dofs() + dof + k);
    }
    for (Eigen::Index i : flat) {
      const Eigen::VectorXd one = Eigen::VectorXd::Constant(1, x[i]);
      auto partial = [&](const Eigen::VectorXd& v) {
        Eigen::VectorXd y = x;
        y[i] = v[0];
        return loss(f, y);
      };
      EXPECT_TRUE(testing::expect_zero_gradient(partial, one, Eigen::VectorXd::Constant(1, g[i])))
          << name_of(i);
    }
    // The other coordinates still get their gradients.
    EXPECT_NE(g[6 * kFrames + dof], 0.0);
  }
}

TEST_F(VjpTest, OverwritesAStaleGradient) {
  const MotionParams p = random_pose(5, [](std::mt19937&) { return 1.0; });
  const RandomFunctional f(kFrames, model_.num_bodies(), 5);
  BodyStates states;
  forward_kinematics(model_, p, states);
  MotionParams fresh, stale = MotionParams::zeros(kFrames, model_.num_dofs());
  stale.joint_dof.setConstant(1e3);
  stale.root_pos.setConstant(-7.0);
  forward_kinematics_vjp(model_, p, states, f.adjoints(states), fresh);
  forward_kinematics_vjp(model_, p, states, f.adjoints(states), stale);
  EXPECT_EQ(fresh.joint_dof, stale.joint_dof);
  EXPECT_EQ(fresh.root_pos, stale.root_pos);
}

TEST_F(VjpTest, ReusedWorkspaceGivesTheSameBitsAsAFreshOne) {
  // Scratch left by an earlier call must not leak into the next one.
  KinematicsWorkspace workspace;
  for (unsigned seed : {11u, 12u, 11u}) {
    SCOPED_TRACE(seed);
    const MotionParams p = random_pose(seed, [](std::mt19937&) { return 1.0; });
    const RandomFunctional f(kFrames, model_.num_bodies(), seed);
    BodyStates states;
    forward_kinematics(model_, p, states);
    const BodyAdjoints adjoints = f.adjoints(states);
    MotionParams reused, fresh;
    forward_kinematics_vjp(model_, p, states, adjoints, reused, workspace);
    forward_kinematics_vjp(model_, p, states, adjoints, fresh);
    EXPECT_EQ(reused.root_pos, fresh.root_pos);
    EXPECT_EQ(reused.root_exp_map, fresh.root_exp_map);
    EXPECT_EQ(reused.joint_dof, fresh.joint_dof);
  }
}

TEST_F(VjpTest, FramePassInAnyOrderGivesTheBitsOfTheWholeCall) {
  // Callers fuse the frame pass with their own per-frame work, in whatever order their
  // threads take the frames; the last frame first and the first last here.
  const MotionParams p = random_pose(13, [](std::mt19937&) { return 1.0; });
  const RandomFunctional f(kFrames, model_.num_bodies(), 13);
  BodyStates states;
  forward_kinematics(model_, p, states);
  const BodyAdjoints adjoints = f.adjoints(states);
  MotionParams whole, by_frame;
  forward_kinematics_vjp(model_, p, states, adjoints, whole);
  KinematicsWorkspace workspace;
  prepare_forward_kinematics_vjp(model_, p, states, adjoints, by_frame, workspace);
  ASSERT_EQ(by_frame.num_frames(), kFrames);
  for (int t = kFrames - 1; t >= 0; --t)
    forward_kinematics_vjp_frame(model_, p, states, adjoints, t, by_frame, workspace);
  EXPECT_EQ(whole.root_pos, by_frame.root_pos);
  EXPECT_EQ(whole.root_exp_map, by_frame.root_exp_map);
  EXPECT_EQ(whole.joint_dof, by_frame.joint_dof);
  // And prepare checks the sizes as the whole call does.
  BodyStates short_states = states;
  short_states.joint_rot.clear();
  EXPECT_THROW(
      prepare_forward_kinematics_vjp(model_, p, short_states, adjoints, by_frame, workspace),
      std::invalid_argument);
}

TEST_F(VjpTest, RejectsStatesWhoseArraysDoNotMatchTheirCounts) {
  const MotionParams p = random_pose(5, [](std::mt19937&) { return 1.0; });
  const RandomFunctional f(kFrames, model_.num_bodies(), 5);
  BodyStates states;
  forward_kinematics(model_, p, states);
  const BodyAdjoints adjoints = f.adjoints(states);
  states.joint_rot.clear();  // counts still say kFrames by num_bodies
  MotionParams grad;
  EXPECT_THROW(forward_kinematics_vjp(model_, p, states, adjoints, grad), std::invalid_argument);
}

}  // namespace
}  // namespace motionopt
