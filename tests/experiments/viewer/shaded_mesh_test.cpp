#include "io/export/shaded_mesh.h"

#include <cmath>
#include <map>

#include <gtest/gtest.h>

namespace motionopt {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Volume by the divergence theorem; exact for a closed, consistently outward-wound mesh.
double enclosed_volume(const ShadedMesh& mesh) {
  double volume = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    volume += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]])) / 6.0;
  }
  return volume;
}

// Every triangle's winding agrees with the vertex normals (outward).
void expect_outward(const ShadedMesh& mesh) {
  ASSERT_EQ(mesh.vertices.size(), mesh.normals.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d face =
        (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    ASSERT_GT(face.norm(), 0.0) << "degenerate triangle";
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(mesh.normals[t[c]].norm(), 1.0, 1e-12);
      EXPECT_GT(face.dot(mesh.normals[t[c]]), 0.0);
    }
  }
}

TEST(ShadedMeshTest, SphereOnItsRadiusWithNearlyItsVolume) {
  const ShadedMesh mesh = sphere_mesh(0.5, 32);
  for (const auto& v : mesh.vertices) EXPECT_NEAR(v.norm(), 0.5, 1e-12);
  expect_outward(mesh);
  const double exact = 4.0 / 3.0 * kPi * 0.125;
  EXPECT_NEAR(enclosed_volume(mesh), exact, 0.03 * exact);
  EXPECT_LT(enclosed_volume(mesh), exact);  // inscribed
}

TEST(ShadedMeshTest, CapsuleAtRadiusFromItsSegment) {
  const double r = 0.05, h = 0.2;
  const ShadedMesh mesh = capsule_mesh(r, h, 24);
  for (const auto& v : mesh.vertices) {
    const Eigen::Vector3d closest(0, 0, std::clamp(v.z(), -h, h));
    EXPECT_NEAR((v - closest).norm(), r, 1e-12);
  }
  expect_outward(mesh);
  const double exact = kPi * r * r * 2 * h + 4.0 / 3.0 * kPi * r * r * r;
  EXPECT_NEAR(enclosed_volume(mesh), exact, 0.03 * exact);
}

TEST(ShadedMeshTest, BoxAndCylinderVolumes) {
  const ShadedMesh box = box_mesh(Eigen::Vector3d(0.1, 0.2, 0.3));
  expect_outward(box);
  EXPECT_NEAR(enclosed_volume(box), 8 * 0.1 * 0.2 * 0.3, 1e-12);
  EXPECT_EQ(box.triangles.size(), 12u);
  const ShadedMesh cylinder = cylinder_mesh(0.1, 0.25, 64);
  expect_outward(cylinder);
  const double exact = kPi * 0.01 * 0.5;
  EXPECT_NEAR(enclosed_volume(cylinder), exact, 0.01 * exact);
}

TEST(ShadedMeshTest, GeomPoseIsApplied) {
  Geom geom;
  geom.type = GeomType::kCapsule;
  geom.size = Eigen::Vector3d(0.05, 0.1, 0);
  geom.pos = Eigen::Vector3d(1, 2, 3);
  geom.quat = Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()));  // z -> x
  const ShadedMesh mesh = geom_mesh(geom, 16);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (const auto& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  EXPECT_NEAR(lo.x(), 1 - 0.15, 1e-12);
  EXPECT_NEAR(hi.x(), 1 + 0.15, 1e-12);
  EXPECT_NEAR(hi.z(), 3 + 0.05, 1e-12);
  EXPECT_THROW(sphere_mesh(1.0, 2), std::invalid_argument);
}

TEST(ShadedMeshTest, FlatShadedSplitsVerticesAndDropsDegenerateTriangles) {
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}};
  mesh.triangles = {{0, 1, 2}, {0, 1, 3}};  // the second is degenerate (collinear)
  const ShadedMesh flat = flat_shaded(mesh);
  ASSERT_EQ(flat.triangles.size(), 1u);
  ASSERT_EQ(flat.vertices.size(), 3u);
  for (const auto& n : flat.normals) EXPECT_NEAR((n - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace motionopt
