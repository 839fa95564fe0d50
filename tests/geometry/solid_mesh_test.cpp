#include "geometry/solid_mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "tests/common/overlapping_solids.h"
#include "tests/geometry/backends/backend_test_meshes.h"

namespace motionopt {
namespace {

using Eigen::Vector3d;

double area(const TriangleMesh& m) {
  double a = 0.0;
  for (const Eigen::Vector3i& t : m.triangles)
    a += 0.5 *
         (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).norm();
  return a;
}

double union_sdf(const std::vector<std::pair<Vector3d, Vector3d>>& boxes, const Vector3d& p) {
  double best = 1e9;
  for (const auto& [lo, hi] : boxes) best = std::min(best, testing::box_sdf(lo, hi, p));
  return best;
}

// Every surface triangle lies on the union's boundary, and they add up to its area.
void expect_union_surface(const std::vector<std::pair<Vector3d, Vector3d>>& boxes,
                          double expected_area) {
  TriangleMesh mesh;
  mesh.source = "boxes";
  for (const auto& [lo, hi] : boxes) testing::append_box(mesh, lo, hi);
  const SolidMesh solid = make_solid_mesh(mesh);
  EXPECT_TRUE(solid.report.judged);
  EXPECT_NEAR(area(solid.surface), expected_area, 1e-9) << solid.report.summary();
  for (const Eigen::Vector3i& t : solid.surface.triangles) {
    const Vector3d a = solid.surface.vertices[t[0]], b = solid.surface.vertices[t[1]],
                   c = solid.surface.vertices[t[2]];
    const Vector3d centroid = (a + b + c) / 3.0;
    EXPECT_NEAR(union_sdf(boxes, centroid), 0.0, 1e-12);
    // Outward: just in front of the face is air.
    const Vector3d n = (b - a).cross(c - a).normalized();
    EXPECT_GT(union_sdf(boxes, centroid + 1e-6 * n), 0.0);
  }
}

TEST(SolidMesh, OverlappingBoxesKeepOnlyTheUnionBoundary) {
  // 24 + 24 - 3 (A's faces inside B) - 3 (B's inside A).
  expect_union_surface(
      {{Vector3d(0, 0, 0), Vector3d(2, 2, 2)}, {Vector3d(1, 1, 1), Vector3d(3, 3, 3)}}, 42.0);
}

TEST(SolidMesh, StepsTouchingFaceToFaceLoseTheTouchingFaces) {
  // 6 + 4 - 2 * 0.5: the step's side and the riser's lower half touch.
  expect_union_surface(
      {{Vector3d(0, 0, 0), Vector3d(1, 1, 1)}, {Vector3d(1, 0, 0), Vector3d(2, 1, 0.5)}}, 9.0);
}

TEST(SolidMesh, ARotatedBoxThroughTheFloorIsSplitAlongTheFloor) {
  testing::SceneSolid floor, box;
  floor.center = Vector3d(0, 0, -0.5);
  floor.half = Vector3d(2, 2, 0.5);
  box.rotation = Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  box.half = Vector3d(0.5, 0.4, 0.3);
  TriangleMesh mesh;
  testing::append_solid(mesh, floor);
  testing::append_solid(mesh, box);
  const SolidMesh solid = make_solid_mesh(mesh);
  EXPECT_GT(solid.report.split_triangles, 0u) << solid.report.summary();
  for (const Eigen::Vector3i& t : solid.surface.triangles) {
    const Vector3d centroid = (solid.surface.vertices[t[0]] + solid.surface.vertices[t[1]] +
                               solid.surface.vertices[t[2]]) /
                              3.0;
    const double d = std::min(testing::solid_signed_distance(floor, centroid),
                              testing::solid_signed_distance(box, centroid));
    EXPECT_NEAR(d, 0.0, 1e-12) << centroid.transpose();
  }
}

TEST(SolidMesh, InwardClosedComponentIsFlipped) {
  TriangleMesh mesh = testing::box_mesh(Vector3d(0, 0, 0), Vector3d(1, 1, 1));
  testing::append_box(mesh, Vector3d(2, 0, 0), Vector3d(3, 1, 1));
  for (std::size_t t = 12; t < 24; ++t) std::swap(mesh.triangles[t][1], mesh.triangles[t][2]);
  const SolidMesh solid = make_solid_mesh(mesh);
  EXPECT_EQ(solid.report.components, 2u);
  EXPECT_EQ(solid.report.flipped_components, 1u);
  EXPECT_TRUE(solid.winding->inside(Vector3d(2.5, 0.5, 0.5)));
  EXPECT_TRUE(solid.winding->inside(Vector3d(0.5, 0.5, 0.5)));
  EXPECT_FALSE(solid.winding->inside(Vector3d(1.5, 0.5, 0.5)));
  EXPECT_EQ(solid.surface.triangles.size(), 24u);
}

// An open terrain sheet with a hole: solid below, air above; its outer rim gets a curtain,
// the hole none, so the hole is spanned near its own plane.
TEST(SolidMesh, OpenSheetWithHoleIsSolidBelow) {
  TriangleMesh sheet;
  sheet.source = "sheet with hole";
  const int n = 10;  // 0.4 m cells over 4 m
  auto height = [](double x, double y) { return 0.1 * std::sin(x) + 0.05 * y; };
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      sheet.vertices.emplace_back(0.4 * i, 0.4 * j, height(0.4 * i, 0.4 * j));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if ((i == 4 || i == 5) && (j == 4 || j == 5)) continue;  // a 0.8 m hole at (2, 2)
      const int a = i * (n + 1) + j, b = (i + 1) * (n + 1) + j;
      sheet.triangles.emplace_back(a, b, b + 1);
      sheet.triangles.emplace_back(a, b + 1, a + 1);
    }
  const SolidMesh solid = make_solid_mesh(sheet);
  EXPECT_EQ(solid.report.open_components, 1u);
  EXPECT_EQ(solid.report.rim_loops, 2u);
  EXPECT_EQ(solid.report.curtained_loops, 1u);
  EXPECT_EQ(solid.surface.triangles.size(), sheet.triangles.size()) << solid.report.summary();
  int checked = 0;
  for (const Vector3d& p :
       testing::random_points(Vector3d(-1, -1, -1.5), Vector3d(5, 5, 1.5), 3000, 9)) {
    const bool over_sheet = p.x() > 0 && p.x() < 4 && p.y() > 0 && p.y() < 4;
    const double dz = p.z() - height(p.x(), p.y());
    const double hole = std::max(std::abs(p.x() - 2.0), std::abs(p.y() - 2.0)) - 0.4;
    if (std::abs(dz) < 1e-3) continue;
    if (hole < 0.3 && std::abs(dz) < 0.3) continue;  // near the defect
    const bool expected = over_sheet && dz < 0;
    EXPECT_EQ(solid.winding->inside(p), expected) << p.transpose();
    ++checked;
  }
  EXPECT_GT(checked, 2000);
}

// A closed box missing one triangle of its top: the expected sign everywhere but within
// the hole's size of it, where the solid is cut near the missing triangle's plane.
TEST(SolidMesh, ClosedMeshWithOneFaceMissing) {
  TriangleMesh box = testing::box_mesh(Vector3d(0, 0, 0), Vector3d(1, 1, 1));
  int top = -1;
  for (int t = 0; t < 12; ++t) {
    const Eigen::Vector3i& tri = box.triangles[t];
    if (box.vertices[tri[0]].z() == 1 && box.vertices[tri[1]].z() == 1 &&
        box.vertices[tri[2]].z() == 1)
      top = t;
  }
  ASSERT_GE(top, 0);
  box.triangles.erase(box.triangles.begin() + top);
  const SolidMesh solid = make_solid_mesh(box);
  EXPECT_EQ(solid.report.curtained_loops, 0u) << solid.report.summary();
  for (const Vector3d& p :
       testing::random_points(Vector3d::Constant(-0.5), Vector3d::Constant(1.5), 3000, 11)) {
    const double sdf = testing::box_sdf(Vector3d::Zero(), Vector3d::Ones(), p);
    if (std::abs(sdf) < 1e-3) continue;
    if ((p - Vector3d(0.5, 0.5, 1.0)).norm() < 0.75) continue;  // near the hole
    EXPECT_EQ(solid.winding->inside(p), sdf < 0) << p.transpose();
  }
}

TEST(SolidMesh, OverlappingSceneSignsMatchTheExactUnion) {
  const testing::OverlappingSolidsScene scene = testing::overlapping_solids_scene(12.0, 100, 7);
  const SolidMesh solid = make_solid_mesh(scene.mesh);
  std::printf("%s\n", solid.report.summary().c_str());
  EXPECT_LE(solid.report.components, scene.solids.size());  // touching steps share corners
  EXPECT_EQ(solid.report.capped_triangles, 0u);
  int wrong = 0, checked = 0;
  for (const Vector3d& p : testing::random_points(scene.lo, scene.hi, 5000, 13)) {
    const double d = scene.signed_distance(p);
    if (std::abs(d) < 1e-3) continue;
    ++checked;
    if (solid.winding->inside(p) != (d < 0)) ++wrong;
  }
  EXPECT_EQ(wrong, 0) << checked;
}

TEST(SolidMesh, BadInputIsNamed) {
  TriangleMesh m = testing::box_mesh(Vector3d(0, 0, 0), Vector3d(1, 1, 1));
  m.source = "bad.obj";
  m.triangles[3][1] = 99;
  try {
    make_solid_mesh(m);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bad.obj"), std::string::npos) << e.what();
  }
  EXPECT_THROW(make_solid_mesh(TriangleMesh{}), std::invalid_argument);
}

}  // namespace
}  // namespace motionopt
