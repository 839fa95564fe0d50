#include "geometry/character_points.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "geometry/mesh_io.h"
#include "geometry/procedural_terrain.h"
#include "kinematics/mjcf_loader.h"

namespace motionopt {
namespace {

using Eigen::Vector3d;

const std::string kShared = MOTIONOPT_SHARED_DIR;

std::vector<std::vector<Vector3d>> parc_body_points(const std::string& case_name) {
  std::ifstream in(kShared + "/parc/cases/" + case_name + "/body_points.json");
  EXPECT_TRUE(in.good()) << case_name;
  const nlohmann::json j = nlohmann::json::parse(in);
  std::vector<std::vector<Vector3d>> out;
  for (const auto& body : j) {
    out.emplace_back();
    for (const auto& p : body) out.back().emplace_back(p[0], p[1], p[2]);
  }
  return out;
}

// Distance from p to the segment [a, b].
double distance_to_segment(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
  return (p - (a + t * (b - a))).norm();
}

class CharacterPoints : public ::testing::Test {
 protected:
  Model model_ = load_mjcf(kShared + "/parc/humanoid.xml");
};

TEST_F(CharacterPoints, ParcOrientationReproducesParcPointForPoint) {
  PointSamplingOptions o;
  o.parc_capsule_orientation = true;
  const auto ours = sample_body_points(model_, o);
  for (const std::string case_name : {"sfu", "teaser"}) {
    const auto parc = parc_body_points(case_name);
    ASSERT_EQ(ours.size(), parc.size());
    for (size_t b = 0; b < parc.size(); ++b) {
      ASSERT_EQ(ours[b].size(), parc[b].size()) << model_.body(b).name;
      for (size_t k = 0; k < parc[b].size(); ++k) {
        EXPECT_NEAR((ours[b][k] - parc[b][k]).norm(), 0.0, 2e-7)  // PARC is float32
            << model_.body(b).name << " point " << k;
      }
    }
  }
}

TEST_F(CharacterPoints, TrueOrientationDiffersOnlyOnObliqueCapsules) {
  const auto ours = sample_body_points(model_, PointSamplingOptions{});
  const auto parc = parc_body_points("sfu");
  ASSERT_EQ(ours.size(), parc.size());
  const int torso = model_.require_body("torso");
  for (size_t b = 0; b < parc.size(); ++b) {
    ASSERT_EQ(ours[b].size(), parc[b].size());
    for (size_t k = 0; k < parc[b].size(); ++k) {
      // The torso holds the sphere (points 0-11), then the two clavicle capsules, whose
      // axes are oblique: the only points where PARC's pi/2 angle is wrong.
      const bool clavicle = static_cast<int>(b) == torso && k >= 12;
      if (!clavicle) {
        EXPECT_NEAR((ours[b][k] - parc[b][k]).norm(), 0.0, 2e-7) << model_.body(b).name << " " << k;
      }
    }
  }
  // Clavicles: ours lie on the true capsule, PARC's do not.
  const Body& body = model_.body(torso);
  double parc_worst = 0.0;
  size_t k = 12;
  for (const Geom& g : body.geoms) {
    if (g.type != GeomType::kCapsule) continue;
    const Vector3d axis = g.quat * Vector3d::UnitZ();
    const Vector3d a = g.pos - g.size[1] * axis, b = g.pos + g.size[1] * axis;
    for (int n = 0; n < 16; ++n, ++k) {
      EXPECT_NEAR(distance_to_segment(ours[torso][k], a, b), g.size[0], 1e-12) << g.name;
      // Ring points of the cylinder part stay within its length.
      const double t = (ours[torso][k] - a).dot(axis);
      EXPECT_GE(t, -1e-12);
      EXPECT_LE(t, 2 * g.size[1] + 1e-12);
      parc_worst =
          std::max(parc_worst, std::abs(distance_to_segment(parc[torso][k], a, b) - g.size[0]));
      EXPECT_GT((ours[torso][k] - parc[torso][k]).norm(), 1e-4) << g.name << " " << n;
    }
  }
  EXPECT_EQ(k, parc[torso].size());
  EXPECT_GT(parc_worst, 1e-3);  // PARC's tilted rings miss the capsule by millimetres
}

TEST_F(CharacterPoints, FrameMapsZToTheAxis) {
  for (const Vector3d& axis : {Vector3d(0.3, -0.5, 0.8).normalized(), Vector3d(0, 0, -1),
                               Vector3d(0, 1, 0), Vector3d(1, 2, -0.1).normalized()}) {
    const Eigen::Matrix3d r = capsule_sampling_frame(axis, 0.4, false);
    EXPECT_NEAR((r * r.transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
    // z goes to the axis, or to its opposite for axes along z (the capsule is symmetric).
    EXPECT_NEAR(std::abs((r * Vector3d::UnitZ()).dot(axis)), 1.0, 1e-12) << axis.transpose();
  }
  // PARC's frame tilts an oblique axis into the horizontal plane.
  const Vector3d oblique = Vector3d(0.3, -0.5, 0.8).normalized();
  EXPECT_NEAR((capsule_sampling_frame(oblique, 0.4, true) * Vector3d::UnitZ()).z(), 0.0, 1e-12);
}

TEST(CharacterPointsGeoms, CylindersMeshesAndEmptyBodies) {
  const std::string mesh_path =
      std::string(MOTIONOPT_BINARY_DIR) + "/character_points_test_box.obj";
  save_mesh(bumpy_terrain_mesh(1.0, 200, 0.0, 0.5, 1), mesh_path);  // a 1 x 1 x 0.5 box
  ModelSpec spec;
  spec.name = "geoms";
  Body root;
  root.name = "root";
  root.joint = JointType::kRoot;
  Geom cyl;
  cyl.name = "cyl";
  cyl.type = GeomType::kCylinder;
  cyl.size = Vector3d(0.1, 0.2, 0.0);
  cyl.pos = Vector3d(1, 2, 3);
  cyl.quat = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Vector3d(1, 1, 0).normalized()));
  Geom mesh;
  mesh.name = "mesh";
  mesh.type = GeomType::kMesh;
  mesh.mesh_file = mesh_path;
  mesh.mesh_scale = Vector3d(2.0, 1.0, 1.0);
  root.geoms = {cyl, mesh};
  Body child;
  child.name = "empty";
  child.parent = 0;
  spec.bodies = {root, child};
  const Model model(spec);
  PointSamplingOptions o;
  o.mesh_num_points = 50;
  const auto points = sample_body_points(model, o);
  ASSERT_EQ(points.size(), 2u);
  const size_t num_cyl = o.cylinder_num_circle_points * o.cylinder_num_slices + 2;
  ASSERT_EQ(points[0].size(), num_cyl + 50);
  const Vector3d axis = cyl.quat * Vector3d::UnitZ();
  for (size_t k = 0; k + 2 < num_cyl; ++k) {
    const Vector3d d = points[0][k] - cyl.pos;
    EXPECT_NEAR((d - d.dot(axis) * axis).norm(), 0.1, 1e-12);
  }
  for (size_t k = num_cyl; k < points[0].size(); ++k) {
    const Vector3d& p = points[0][k];  // on the scaled box [-1, 1] x [-0.5, 0.5] x [-0.5, 0]
    EXPECT_LE(std::abs(p.x()), 1.0 + 1e-9);
    EXPECT_LE(std::abs(p.y()), 0.5 + 1e-9);
    const double on_face = std::min(
        {1.0 - std::abs(p.x()), 0.5 - std::abs(p.y()), std::abs(p.z()), std::abs(p.z() + 0.5)});
    EXPECT_NEAR(on_face, 0.0, 1e-9) << p.transpose();
  }
  ASSERT_EQ(points[1].size(), 1u);
  EXPECT_EQ(points[1][0], Vector3d::Zero());
  EXPECT_EQ(sample_body_points(model, o), points);  // deterministic

  // By density: the scaled box has 2 (2x1 + 2x0.5 + 1x0.5) = 7 m^2 of surface.
  PointSamplingOptions dense = o;
  dense.mesh_points_per_m2 = 10.0;
  EXPECT_EQ(sample_body_points(model, dense)[0].size(), num_cyl + 70);
  dense.mesh_points_per_m2 = 1e-3;  // at least one point
  EXPECT_EQ(sample_body_points(model, dense)[0].size(), num_cyl + 1);
  dense.mesh_points_per_m2 = 1e7;
  EXPECT_THROW(sample_body_points(model, dense), std::invalid_argument);

  spec.bodies[0].geoms[1].mesh_file = "/nonexistent/thing.stl";
  try {
    sample_body_points(Model(spec), o);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("body root, geom mesh"), std::string::npos) << e.what();
  }
}

// A link as robots publish it: one mesh twice, as a visual geom (contype = conaffinity = 0,
// group 1) and as a collision geom (group 3); plus a body whose only geom is visual.
TEST(CharacterPointsGeoms, CollisionGeomsByDefaultVisualOrAllOnRequestAndGroups) {
  const std::string mesh_path =
      std::string(MOTIONOPT_BINARY_DIR) + "/character_points_test_link.stl";
  TriangleMesh link = bumpy_terrain_mesh(0.2, 20, 0.0, 0.1, 1);
  link.triangles.push_back(link.triangles[0]);  // a duplicate face, as CAD exports have
  save_mesh(link, mesh_path);
  ModelSpec spec;
  Body root;
  root.name = "root";
  root.joint = JointType::kRoot;
  Geom visual;
  visual.name = "visual";
  visual.type = GeomType::kMesh;
  visual.mesh_file = mesh_path;
  visual.contype = visual.conaffinity = 0;
  visual.group = 1;
  Geom collision = visual;
  collision.name = "collision";
  collision.contype = 0;  // conaffinity alone makes it collide (MuJoCo's rule)
  collision.conaffinity = 1;
  collision.group = 3;
  root.geoms = {visual, collision};
  Body shell;
  shell.name = "shell";
  shell.parent = 0;
  shell.geoms = {visual};
  spec.bodies = {root, shell};
  const Model model(spec);
  PointSamplingOptions o;
  o.mesh_num_points = 30;
  BodyPointSamplingReport report;
  const auto points = sample_body_points(model, o, &report);
  EXPECT_EQ(points[0].size(), 30u);
  EXPECT_EQ(points[1].size(), 0u);  // geoms, none of them selected: no points
  EXPECT_EQ(report.geoms_sampled, 1);
  EXPECT_EQ(report.geoms_skipped, 2);
  EXPECT_EQ(report.mesh_faces.duplicate, 1);
  EXPECT_EQ(report.mesh_faces.kept() + 1, static_cast<int64_t>(link.triangles.size()));
  EXPECT_NE(report.summary().find("1 duplicate"), std::string::npos) << report.summary();
  EXPECT_NE(report.summary().find(mesh_path), std::string::npos) << report.summary();

  o.geoms = "visual";
  EXPECT_EQ(sample_body_points(model, o)[0].size(), 30u);
  EXPECT_EQ(sample_body_points(model, o)[1].size(), 30u);
  o.geoms = "all";
  EXPECT_EQ(sample_body_points(model, o)[0].size(), 60u);
  o.geom_groups = {3};
  EXPECT_EQ(sample_body_points(model, o)[0].size(), 30u);
  EXPECT_EQ(sample_body_points(model, o)[1].size(), 0u);
  o.geoms = "visible";
  EXPECT_THROW(sample_body_points(model, o), std::invalid_argument);
}

}  // namespace
}  // namespace motionopt
