#include "geometry/skin/skin_points.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "kinematics/forward_kinematics.h"
#include "kinematics/motion.h"

namespace motionopt {
namespace {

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

struct Box {
  Vec3 centre, half;
  int joint;  // skin joint, weight 1 on every vertex (rigid limbs)
};

// Box corners and triangles (z-up bind pose = the model's zero pose).
void box_mesh(const Box& box, std::vector<Vec3>& v, std::vector<Eigen::Vector3i>& t) {
  const int base = static_cast<int>(v.size());
  for (int i = 0; i < 8; ++i)
    v.push_back(box.centre + Vec3((i & 1 ? 1 : -1) * box.half.x(), (i & 2 ? 1 : -1) * box.half.y(),
                                  (i & 4 ? 1 : -1) * box.half.z()));
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    t.emplace_back(base + q[0], base + q[1], base + q[2]);
    t.emplace_back(base + q[0], base + q[2], base + q[3]);
  }
}

std::string base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    uint32_t n = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) n |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) n |= static_cast<unsigned char>(bytes[i + 2]);
    out += k[(n >> 18) & 63];
    out += k[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? k[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? k[n & 63] : '=';
  }
  return out;
}

// A skinned glTF (y-up, as glTF is), written by our own code: one mesh of the boxes, each
// vertex weighted 1 to its box's joint.
void write_skin(const std::string& path, const std::vector<Box>& boxes,
                const std::vector<std::string>& joint_names) {
  std::vector<Vec3> v;
  std::vector<Eigen::Vector3i> t;
  std::vector<int> vertex_joint;
  for (const Box& b : boxes) {
    box_mesh(b, v, t);
    vertex_joint.resize(v.size(), b.joint);
  }
  std::string buffer;
  auto put = [&](const void* p, size_t n) { buffer.append(static_cast<const char*>(p), n); };
  for (const Vec3& p : v) {
    const float f[3] = {float(p.x()), float(p.z()), float(-p.y())};  // z-up -> y-up
    put(f, sizeof f);
  }
  const size_t joints_at = buffer.size();
  for (int j : vertex_joint) {
    const unsigned char jj[4] = {static_cast<unsigned char>(j), 0, 0, 0};
    put(jj, 4);
  }
  const size_t weights_at = buffer.size();
  for (size_t i = 0; i < v.size(); ++i) {
    const float w[4] = {1, 0, 0, 0};
    put(w, sizeof w);
  }
  const size_t indices_at = buffer.size();
  for (const Eigen::Vector3i& tri : t)
    for (int c = 0; c < 3; ++c) {
      const uint16_t i = static_cast<uint16_t>(tri[c]);
      put(&i, 2);
    }
  const size_t n = v.size();
  nlohmann::json g;
  g["asset"] = {{"version", "2.0"}};
  g["buffers"] = {{{"byteLength", buffer.size()},
                   {"uri", "data:application/octet-stream;base64," + base64(buffer)}}};
  g["bufferViews"] = {
      {{"buffer", 0}, {"byteOffset", 0}, {"byteLength", joints_at}},
      {{"buffer", 0}, {"byteOffset", joints_at}, {"byteLength", weights_at - joints_at}},
      {{"buffer", 0}, {"byteOffset", weights_at}, {"byteLength", indices_at - weights_at}},
      {{"buffer", 0}, {"byteOffset", indices_at}, {"byteLength", buffer.size() - indices_at}}};
  g["accessors"] = {
      {{"bufferView", 0}, {"componentType", 5126}, {"count", n}, {"type", "VEC3"}},
      {{"bufferView", 1}, {"componentType", 5121}, {"count", n}, {"type", "VEC4"}},
      {{"bufferView", 2}, {"componentType", 5126}, {"count", n}, {"type", "VEC4"}},
      {{"bufferView", 3}, {"componentType", 5123}, {"count", 3 * t.size()}, {"type", "SCALAR"}}};
  nlohmann::json primitive = {{"attributes", {{"POSITION", 0}, {"JOINTS_0", 1}, {"WEIGHTS_0", 2}}},
                              {"indices", 3}};
  nlohmann::json mesh = {{"name", "figure"}, {"primitives", nlohmann::json::array({primitive})}};
  g["meshes"] = nlohmann::json::array({mesh});
  nlohmann::json nodes = nlohmann::json::array();
  std::vector<int> joints;
  for (const std::string& name : joint_names) {
    joints.push_back(static_cast<int>(nodes.size()));
    nodes.push_back({{"name", name}});
  }
  nodes.push_back({{"name", "skin_mesh"}, {"mesh", 0}, {"skin", 0}});
  g["nodes"] = nodes;
  g["skins"] = {{{"joints", joints}}};
  std::ofstream(path) << g.dump();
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
