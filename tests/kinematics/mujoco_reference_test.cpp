// Forward kinematics against MuJoCo's mj_kinematics (the MJCF reference) at random poses:
// the robot example (one hinge per body) and PARC's humanoid (three hinges in a body, which
// MuJoCo composes in document order and motionopt reads as one spherical joint: MuJoCo gets
// the hinge angles, motionopt the product of the three hinge rotations). Body frames are
// compared; MuJoCo 2.2 recentres mesh geoms, so geom frames differ by design.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <regex>
#include <sstream>
#include <string>

#include "experiments/app/robot_example.h"
#include "kinematics/forward_kinematics.h"
#include "kinematics/mjcf_loader.h"
#include "kinematics/motion.h"

#if MOTIONOPT_HAVE_MUJOCO
#include <mujoco/mujoco.h>
#endif

namespace motionopt {
namespace {

namespace fs = std::filesystem;

#if MOTIONOPT_HAVE_MUJOCO

struct Worst {
  double position = 0.0, rotation = 0.0;
};

// Random joint angles within each hinge's range (wider where unlimited) and a random root,
// then both FKs; returns the worst body-frame differences over `poses` poses.
Worst compare_at_random_poses(const std::string& mjcf_for_mujoco, const Model& model, int poses) {
  char error[1000] = "";
  mjModel* m = mj_loadXML(mjcf_for_mujoco.c_str(), nullptr, error, sizeof error);
  if (!m) {
    ADD_FAILURE() << "MuJoCo refused " << mjcf_for_mujoco << ": " << error;
    return {};
  }
  mjData* d = mj_makeData(m);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Worst worst;
  EXPECT_EQ(m->nbody, model.num_bodies() + 1);  // MuJoCo's body 0 is the world
  for (int pose = 0; pose < poses; ++pose) {
    MotionParams params = MotionParams::zeros(1, model.num_dofs());
    mj_resetData(m, d);
    // Root: free joint qpos = pos, quat (w x y z).
    const Vec3 root_pos(u(rng), u(rng), 1.0 + u(rng));
    const Quat root_rot = Quat(u(rng), u(rng), u(rng), u(rng)).normalized();
    for (int k = 0; k < 3; ++k) d->qpos[k] = root_pos[k];
    d->qpos[3] = root_rot.w();
    d->qpos[4] = root_rot.x();
    d->qpos[5] = root_rot.y();
    d->qpos[6] = root_rot.z();
    params.root_pos.row(0) = root_pos.transpose();
    const Vec3 root_w = exp_map_from_quat(root_rot);
    params.root_exp_map.row(0) = root_w.transpose();
    for (int b = 1; b < model.num_bodies(); ++b) {
      const Body& body = model.body(b);
      const int mb = mj_name2id(m, mjOBJ_BODY, body.name.c_str());
      EXPECT_EQ(mb, b + 1) << body.name;
      Quat joint = Quat::Identity();
      for (int k = 0; k < m->body_jntnum[mb]; ++k) {
        const int j = m->body_jntadr[mb] + k;
        EXPECT_EQ(m->jnt_type[j], mjJNT_HINGE) << body.name;
        double lo = -2.0, hi = 2.0;
        if (m->jnt_limited[j]) {
          lo = m->jnt_range[2 * j];
          hi = m->jnt_range[2 * j + 1];
        }
        const double angle = lo + (hi - lo) * (0.5 + 0.5 * u(rng));
        d->qpos[m->jnt_qposadr[j]] = angle;
        const Vec3 axis(m->jnt_axis[3 * j], m->jnt_axis[3 * j + 1], m->jnt_axis[3 * j + 2]);
        joint = joint * quat_from_axis_angle(axis.normalized(), angle);
        if (body.joint == JointType::kHinge) params.joint_dof(0, body.dof_offset) = angle;
      }
      if (body.joint == JointType::kSpherical)
        dofs_from_joint_rotation(body, joint, &params.joint_dof(0, body.dof_offset));
    }
    mj_kinematics(m, d);
    BodyStates states;
    forward_kinematics(model, params, states);
    for (int b = 0; b < model.num_bodies(); ++b) {
      const Vec3 p(d->xpos[3 * (b + 1)], d->xpos[3 * (b + 1) + 1], d->xpos[3 * (b + 1) + 2]);
      const double* q = d->xquat + 4 * (b + 1);
      const Quat r(q[0], q[1], q[2], q[3]);
      worst.position = std::max(worst.position, (states.position(0, b) - p).norm());
      worst.rotation = std::max(worst.rotation, states.rotation(0, b).angularDistance(r));
    }
  }
  mj_deleteData(d);
  mj_deleteModel(m);
  return worst;
}

TEST(MujocoReference, RobotExampleBodyFramesMatchMjKinematics) {
  const fs::path dir = fs::path(MOTIONOPT_BINARY_DIR) / "mujoco_reference_robot";
  fs::remove_all(dir);
  const RobotExampleOutputs robot = generate_robot_example(dir.string(), 1);
  const Model model = load_mjcf(robot.character);
  ASSERT_GE(model.num_bodies(), 20);
  // MuJoCo 2.2 loads the file exactly as written.
  const Worst worst = compare_at_random_poses(robot.character, model, 50);
  std::cout << "  robot example, 50 poses: worst body position error " << worst.position
            << " m, rotation " << worst.rotation << " rad\n";
  EXPECT_LT(worst.position, 1e-9);
  EXPECT_LT(worst.rotation, 1e-9);
}

TEST(MujocoReference, ParcHumanoidBodyFramesMatchMjKinematics) {
  const std::string original = std::string(MOTIONOPT_SHARED_DIR) + "/parc/humanoid.xml";
  if (!fs::exists(original)) GTEST_SKIP() << original << " not found (MOTIONOPT_SHARED_DIR)";
  // PARC's file names a material it never defines, which MuJoCo refuses: a copy without
  // material attributes (motionopt reads the original).
  std::ifstream in(original);
  std::stringstream text;
  text << in.rdbuf();
  const std::string cleaned =
      std::regex_replace(text.str(), std::regex(" material=\"[^\"]*\""), "");
  const fs::path copy = fs::path(MOTIONOPT_BINARY_DIR) / "mujoco_reference_humanoid.xml";
  std::ofstream(copy) << cleaned;
  const Model model = load_mjcf(original);
  const Worst worst = compare_at_random_poses(copy.string(), model, 50);
  std::cout << "  PARC humanoid, 50 poses: worst body position error " << worst.position
            << " m, rotation " << worst.rotation << " rad\n";
  EXPECT_LT(worst.position, 1e-9);
  EXPECT_LT(worst.rotation, 1e-9);
}

#else

TEST(MujocoReference, Skipped) {
  GTEST_SKIP() << "libmujoco-dev (mujoco/mujoco.h, libmujoco) was not found when configuring; "
                  "install it (.ci/install-deps) to compare forward kinematics with MuJoCo";
}

#endif

}  // namespace
}  // namespace motionopt
