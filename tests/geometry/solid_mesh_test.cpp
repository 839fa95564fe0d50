#include "geometry/solid_mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "tests/common/overlapping_solids.h"
#include "tests/common/sloppy_meshes.h"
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

testing::SloppyMesh damaged(const std::string& name) {
  for (const testing::SloppyMesh& m : testing::damaged_meshes())
    if (m.name == name) return m;
  throw std::logic_error("no damaged mesh " + name);
}

// The expected sign at random points off the surface and away from the defect.
void expect_signs_away_from_the_defect(const testing::SloppyMesh& m, const SolidMesh& solid) {
  int checked = 0;
  for (const Vector3d& p : testing::random_points(m.lo, m.hi, 3000, 9)) {
    if (m.near_defect(p) || testing::distance_to_faces(m.surface, p) < 1e-3) continue;
    EXPECT_EQ(solid.winding->inside(p), m.inside(p)) << m.name << ": " << p.transpose();
    ++checked;
  }
  EXPECT_GT(checked, 1500) << m.name;
}

// An open terrain sheet with holes: solid below, air above; its outer rim gets a curtain,
// the holes none, so each hole is spanned near its own plane.
TEST(SolidMesh, OpenSheetWithHolesIsSolidBelow) {
  const testing::SloppyMesh sheet = damaged("a terrain sheet with holes");
  const SolidMesh solid = make_solid_mesh(sheet.mesh);
  EXPECT_EQ(solid.report.open_components, 1u);
  EXPECT_EQ(solid.report.rim_loops, 3u);
  EXPECT_EQ(solid.report.curtained_loops, 1u);
  EXPECT_GT(solid.report.open_rim_edges, 0u);
  EXPECT_EQ(solid.surface.triangles.size(), sheet.mesh.triangles.size())
      << solid.report.summary();
  expect_signs_away_from_the_defect(sheet, solid);
}

// A closed box missing one triangle of its top: the expected sign everywhere but within
// the hole's size of it, where the solid is cut near the missing triangle's plane.
TEST(SolidMesh, ClosedMeshWithOneFaceMissing) {
  const testing::SloppyMesh box = damaged("a closed mesh with one face missing");
  const SolidMesh solid = make_solid_mesh(box.mesh);
  EXPECT_EQ(solid.report.curtained_loops, 0u) << solid.report.summary();
  expect_signs_away_from_the_defect(box, solid);
}

// Every face twice (the copies with vertices of their own) counts once: the box's own 12
// faces, no rim, nothing dropped.
TEST(SolidMesh, RepeatedFacesCountOnce) {
  const testing::SloppyMesh box = damaged("duplicated triangles");
  const SolidMesh solid = make_solid_mesh(box.mesh);
  EXPECT_EQ(solid.report.repeated_triangles, 12u);
  EXPECT_EQ(solid.report.rim_loops, 0u);
  EXPECT_EQ(solid.surface.triangles.size(), 12u) << solid.report.summary();
  expect_signs_away_from_the_defect(box, solid);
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
