#include "geometry/skin/skin_points.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <fstream>
#include <iostream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "kinematics/forward_kinematics.h"
#include "kinematics/motion.h"
#include "tests/common/skinned_gltf.h"

namespace motionopt {
namespace {

using testing::Box;
using testing::box_mesh;
using testing::write_skin;

// pelvis (root) -> left_leg (hinge), right_leg (hinge, turned), torso (spherical).
Model figure() {
  ModelSpec spec;
  spec.name = "figure";
  auto add = [&](const std::string& name, int parent, JointType joint, Vec3 pos, Quat rot) {
    Body b;
    b.name = name;
    b.parent = parent;
    b.joint = joint;
    b.local_pos = pos;
    b.local_rot = rot;
    b.hinge_axis = Vec3::UnitY();
    spec.bodies.push_back(b);
  };
  add("pelvis", -1, JointType::kRoot, Vec3::Zero(), Quat::Identity());
  add("left_leg", 0, JointType::kHinge, Vec3(0, 0.1, -0.1), Quat::Identity());
  add("right_leg", 0, JointType::kHinge, Vec3(0, -0.1, -0.1),
      Quat(Eigen::AngleAxisd(0.4, Vec3(0.3, 1, 0.2).normalized())));
  add("torso", 0, JointType::kSpherical, Vec3(0, 0, 0.2), Quat::Identity());
  assign_dof_layout(spec);
  return Model(spec);
}

Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Minimise over the triangle by projecting onto the plane, then onto edges if outside.
  const Vec3 n = (b - a).cross(c - a).normalized();
  const Vec3 q = p - n * n.dot(p - a);
  auto inside = [&](const Vec3& x) {
    return (b - a).cross(x - a).dot(n) >= 0 && (c - b).cross(x - b).dot(n) >= 0 &&
           (a - c).cross(x - c).dot(n) >= 0;
  };
  if (inside(q)) return q;
  Vec3 best = a;
  for (const auto& [u, w] : {std::pair<Vec3, Vec3>{a, b}, {b, c}, {c, a}}) {
    const double s = std::clamp((p - u).dot(w - u) / (w - u).squaredNorm(), 0.0, 1.0);
    const Vec3 x = u + s * (w - u);
    if ((x - p).norm() < (best - p).norm()) best = x;
  }
  return best;
}

const std::vector<std::string> kJoints = {"pelvis", "LeftLeg", "right_leg", "torso", "Tail"};
// Bind pose boxes: limbs around their bodies' zero-pose frames.
std::vector<Box> figure_boxes(const Model& model) {
  BodyStates zero;
  forward_kinematics(model, MotionParams::zeros(1, model.num_dofs()), zero);
  return {{Vec3(0, 0, 0), Vec3(0.1, 0.15, 0.08), 0},
          {zero.position(0, 1) + Vec3(0, 0, -0.2), Vec3(0.05, 0.05, 0.2), 1},
          {zero.position(0, 2) + Vec3(0.02, 0, -0.2), Vec3(0.05, 0.05, 0.2), 2},
          {zero.position(0, 3) + Vec3(0, 0, 0.15), Vec3(0.12, 0.15, 0.15), 3}};
}

TEST(SkinPoints, PosedPointsLieOnThePosedSkinAndBelongToTheirLimb) {
  const Model model = figure();
  const std::vector<Box> boxes = figure_boxes(model);
  const std::string path = std::string(MOTIONOPT_BINARY_DIR) + "/skin_points_test_figure.gltf";
  write_skin(path, boxes, kJoints);
  SkinSamplingOptions o;
  o.file = path;
  o.joint_to_body = {{"LeftLeg", "left_leg"}};
  o.num_points = 800;
  const auto points = sample_skin_points(model, o);
  ASSERT_EQ(points.size(), 4u);
  size_t total = 0;
  for (const auto& body : points) {
    EXPECT_GT(body.size(), 20u);
    total += body.size();
  }
  EXPECT_EQ(total, 800u);

  BodyStates zero, posed;
  forward_kinematics(model, MotionParams::zeros(1, model.num_dofs()), zero);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  MotionParams p = MotionParams::zeros(5, model.num_dofs());
  for (int i = 0; i < p.root_pos.size(); ++i) p.root_pos.data()[i] = u(rng);
  for (int i = 0; i < p.root_exp_map.size(); ++i) p.root_exp_map.data()[i] = u(rng);
  for (int i = 0; i < p.joint_dof.size(); ++i) p.joint_dof.data()[i] = u(rng);
  forward_kinematics(model, p, posed);
  double worst = 0.0;
  for (int t = 0; t < 5; ++t) {
    for (int b = 0; b < 4; ++b) {
      // The posed skin of body b's limb: linear blend skinning with its one joint.
      std::vector<Vec3> v;
      std::vector<Eigen::Vector3i> tris;
      box_mesh(boxes[b], v, tris);
      const Quat r = posed.rotation(t, b) * zero.rotation(0, b).conjugate();
      for (Vec3& x : v) x = r * (x - zero.position(0, b)) + posed.position(t, b);
      for (const Vec3& local : points[b]) {
        const Vec3 x = posed.rotation(t, b) * local + posed.position(t, b);
        double d = 1e9;
        for (const auto& tri : tris)
          d = std::min(d, (closest_on_triangle(x, v[tri[0]], v[tri[1]], v[tri[2]]) - x).norm());
        worst = std::max(worst, d);
      }
    }
  }
  std::cout << "  worst distance of a posed point to its limb's posed skin: " << worst << " m\n";
  EXPECT_LT(worst, 1e-3);
  // Same options, same points.
  EXPECT_EQ(sample_skin_points(model, o), points);
}

// The same skin as a binary .glb gives the same points, bit for bit.
TEST(SkinPoints, BinaryGlbReadsAsTheTextGltf) {
  const Model model = figure();
  const std::vector<Box> boxes = figure_boxes(model);
  const std::string dir = std::string(MOTIONOPT_BINARY_DIR) + "/skin_points_test_figure";
  write_skin(dir + ".gltf", boxes, kJoints);
  write_skin(dir + ".glb", boxes, kJoints, true);
  SkinSamplingOptions o;
  o.joint_to_body = {{"LeftLeg", "left_leg"}};
  o.num_points = 300;
  o.file = dir + ".gltf";
  const auto text = sample_skin_points(model, o);
  o.file = dir + ".glb";
  const auto binary = sample_skin_points(model, o);
  ASSERT_EQ(binary.size(), 4u);
  EXPECT_EQ(binary, text);
  // A truncated .glb is a clear error naming the file.
  {
    std::ifstream in(dir + ".glb", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(dir + "_cut.glb", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  o.file = dir + "_cut.glb";
  try {
    sample_skin_points(model, o);
    ADD_FAILURE() << "a truncated .glb was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("_cut.glb"), std::string::npos) << e.what();
  }
}

TEST(SkinPoints, AWeightedJointWithoutABodyIsAClearError) {
  const Model model = figure();
  std::vector<Box> boxes = figure_boxes(model);
  boxes.push_back({Vec3(-0.3, 0, 0), Vec3(0.02, 0.02, 0.1), 4});  // weighted to "Tail"
  const std::string path = std::string(MOTIONOPT_BINARY_DIR) + "/skin_points_test_tail.gltf";
  write_skin(path, boxes, kJoints);
  SkinSamplingOptions o;
  o.file = path;
  o.joint_to_body = {{"LeftLeg", "left_leg"}};
  try {
    sample_skin_points(model, o);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path), std::string::npos) << m;
    EXPECT_NE(m.find("'Tail'"), std::string::npos) << m;
    EXPECT_NE(m.find("skin_body_map"), std::string::npos) << m;
  }
  // Without the map, LeftLeg names no body either.
  o.joint_to_body.clear();
  boxes.pop_back();
  write_skin(path, boxes, kJoints);
  EXPECT_THROW(sample_skin_points(model, o), std::runtime_error);
  o.file = std::string(MOTIONOPT_BINARY_DIR) + "/no_such_skin.glb";
  EXPECT_THROW(sample_skin_points(model, o), std::runtime_error);
}

}  // namespace
}  // namespace motionopt
