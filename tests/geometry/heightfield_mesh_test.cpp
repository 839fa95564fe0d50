#include "geometry/heightfield_mesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "geometry/heightfield_sdf.h"
#include "geometry/mesh_check.h"
#include "geometry/procedural_terrain.h"

namespace motionopt {
namespace {

double column_volume(const Heightfield& hf, double floor_depth) {
  const double floor_z = *std::min_element(hf.heights.begin(), hf.heights.end()) - floor_depth;
  double v = 0.0;
  for (double h : hf.heights) v += (h - floor_z) * hf.dx * hf.dx;
  return v;
}

void expect_closed_blocky_mesh(const Heightfield& hf, double floor_depth) {
  const TriangleMesh mesh = heightfield_to_mesh(hf, floor_depth);
  const MeshReport r = check_mesh(mesh);
  EXPECT_TRUE(r.watertight()) << r.summary();
  EXPECT_EQ(r.degenerate_triangles, 0u) << r.summary();
  EXPECT_EQ(r.unreferenced_vertices, 0u);
  const double expected = column_volume(hf, floor_depth);
  EXPECT_NEAR(r.signed_volume, expected, 1e-10 * expected);
  // Every vertex and triangle centre above the floor lies on the SDF's zero level set.
  const HeightfieldSignedDistance sdf(hf);
  const double floor_z = *std::min_element(hf.heights.begin(), hf.heights.end()) - floor_depth;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d c =
        (mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]]) / 3.0;
    if (c.z() <= floor_z + 1e-12) continue;
    ASSERT_NEAR(sdf.value(c), 0.0, 1e-12) << c.transpose();
  }
}

TEST(HeightfieldMesh, RandomHeightsAreClosedWithColumnVolume) {
  expect_closed_blocky_mesh(
      random_heightfield(HeightfieldGrid{13, 9, 0.1, {0.2, -0.4}}, -0.3, 0.8, 1), 0.5);
}

TEST(HeightfieldMesh, FewDistinctHeightsAndCheckerboards) {
  // Integer heights produce equal neighbours, T-junction candidates and checkerboard corners.
  Heightfield hf = random_heightfield(HeightfieldGrid{17, 14, 0.25, {0.0, 0.0}}, 0.0, 1.0, 2);
  for (double& h : hf.heights) h = std::floor(h * 3.0);
  expect_closed_blocky_mesh(hf, 0.3);
  Heightfield checker = flat_heightfield(HeightfieldGrid{6, 5, 1.0, {0.0, 0.0}}, 0.0);
  for (int i = 0; i < checker.nx; ++i) {
    for (int j = 0; j < checker.ny; ++j) checker.height(i, j) = ((i + j) % 2) ? 1.0 : 0.0;
  }
  expect_closed_blocky_mesh(checker, 1.0);
}

TEST(HeightfieldMesh, ProceduralTerrainsAndTinyGrids) {
  const HeightfieldGrid grid{30, 20, 0.1, {-1.0, -1.0}};
  expect_closed_blocky_mesh(boxes_heightfield(grid, 15, 0.1, 1.0, 6, 3), 0.2);
  expect_closed_blocky_mesh(pits_heightfield(grid, 8, 0.5, 6, 4), 0.2);
  expect_closed_blocky_mesh(stairs_heightfield(grid, 0.2, 4), 0.2);
  expect_closed_blocky_mesh(flat_heightfield(HeightfieldGrid{1, 1, 0.5, {0, 0}}, 0.3), 0.1);
  expect_closed_blocky_mesh(random_heightfield(HeightfieldGrid{1, 7, 0.5, {0, 0}}, 0, 1, 5), 0.1);
  expect_closed_blocky_mesh(random_heightfield(HeightfieldGrid{6, 1, 0.5, {0, 0}}, 0, 1, 6), 0.1);
}

TEST(HeightfieldMesh, FlatGroundIsAFewTrianglesPerCell) {
  const TriangleMesh m =
      heightfield_to_mesh(flat_heightfield(HeightfieldGrid{10, 8, 0.1, {0, 0}}), 1.0);
  // Tops: 2 per cell; outer walls: 2 per boundary cell side; floor: one strip per x column,
  // the two outer strips fanned to the 8 + 1 nodes of their side (8 + 1 triangles each).
  const size_t nx = 10, ny = 8;
  EXPECT_EQ(m.triangles.size(), 2 * nx * ny + 2 * (2 * nx + 2 * ny) + 2 * (ny + 1) + 2 * (nx - 2));
}

TEST(HeightfieldMesh, RejectsBadFloorDepth) {
  const Heightfield hf = flat_heightfield(HeightfieldGrid{2, 2, 0.1, {0, 0}});
  EXPECT_THROW(heightfield_to_mesh(hf, 0.0), std::invalid_argument);
  EXPECT_THROW(heightfield_to_mesh(hf, std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace motionopt
