#include "geometry/mesh_check.h"

#include <gtest/gtest.h>

#include <cmath>

namespace motionopt {
namespace {

// A unit cube [0, 1]^3, 12 triangles, oriented outward.
TriangleMesh cube() {
  TriangleMesh m;
  for (int k = 0; k < 8; ++k) m.vertices.emplace_back(k & 1, (k >> 1) & 1, (k >> 2) & 1);
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.emplace_back(q[0], q[1], q[2]);
    m.triangles.emplace_back(q[0], q[2], q[3]);
  }
  return m;
}

TEST(MeshCheck, CubeIsWatertightWithUnitVolume) {
  const MeshReport r = check_mesh(cube());
  EXPECT_TRUE(r.watertight()) << r.summary();
  EXPECT_EQ(r.num_edges, 18u);
  EXPECT_NEAR(r.signed_volume, 1.0, 1e-15);
  EXPECT_EQ(r.degenerate_triangles, 0u);
  EXPECT_EQ(r.unreferenced_vertices, 0u);
}

TEST(MeshCheck, DetectsHoleFlipDuplicateAndBadData) {
  TriangleMesh open = cube();
  open.triangles.pop_back();
  MeshReport r = check_mesh(open);
  EXPECT_EQ(r.boundary_edges, 3u);
  EXPECT_FALSE(r.closed());

  TriangleMesh flipped = cube();
  std::swap(flipped.triangles[0][1], flipped.triangles[0][2]);
  r = check_mesh(flipped);
  EXPECT_TRUE(r.closed());
  EXPECT_EQ(r.inconsistent_edges, 3u);
  EXPECT_FALSE(r.watertight());

  TriangleMesh inverted = cube();
  for (auto& t : inverted.triangles) std::swap(t[1], t[2]);
  r = check_mesh(inverted);
  EXPECT_TRUE(r.consistently_oriented());
  EXPECT_NEAR(r.signed_volume, -1.0, 1e-15);
  EXPECT_FALSE(r.watertight());  // oriented inward

  TriangleMesh fin = cube();
  fin.vertices.emplace_back(0.5, 0.5, 2.0);
  fin.triangles.emplace_back(4, 5, 8);  // a fin on the top edge 4-5
  fin.triangles.emplace_back(5, 4, 8);
  r = check_mesh(fin);
  EXPECT_EQ(r.non_manifold_edges, 1u);

  TriangleMesh bad = cube();
  bad.vertices[3].x() = std::nan("");
  bad.vertices.emplace_back(9, 9, 9);
  bad.triangles.emplace_back(0, 1, 42);
  bad.triangles.emplace_back(2, 2, 3);
  r = check_mesh(bad);
  EXPECT_EQ(r.non_finite_vertices, 1u);
  EXPECT_EQ(r.invalid_indices, 1u);
  EXPECT_EQ(r.degenerate_triangles, 1u);
  EXPECT_EQ(r.unreferenced_vertices, 1u);
  EXPECT_NE(r.summary().find("invalid indices 1"), std::string::npos);
}

}  // namespace
}  // namespace motionopt
