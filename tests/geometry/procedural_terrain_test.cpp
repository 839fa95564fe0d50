#include "geometry/procedural_terrain.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "geometry/heightfield_mesh.h"
#include "geometry/mesh_check.h"

namespace motionopt {
namespace {

using Eigen::Vector3d;

// Generalized winding number (sum of signed solid angles / 4 pi): 1 inside, 0 outside.
double winding_number(const TriangleMesh& m, const Vector3d& p) {
  double total = 0.0;
  for (const Eigen::Vector3i& t : m.triangles) {
    const Vector3d a = m.vertices[t[0]] - p, b = m.vertices[t[1]] - p, c = m.vertices[t[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    total += 2.0 * std::atan2(num, den);
  }
  return total / (4.0 * M_PI);
}

void expect_watertight(const TriangleMesh& m) {
  const MeshReport r = check_mesh(m);
  EXPECT_TRUE(r.watertight()) << m.source << ": " << r.summary();
  EXPECT_EQ(r.degenerate_triangles, 0u) << m.source;
}

TEST(ProceduralTerrain, HeightfieldGenerators) {
  const HeightfieldGrid grid{20, 15, 0.1, {1.0, 2.0}};
  const Heightfield stairs = stairs_heightfield(grid, 0.2, 4);
  for (int i = 0; i < grid.nx; ++i) EXPECT_DOUBLE_EQ(stairs.height(i, 3), 0.2 * (i / 4));
  const Heightfield boxes = boxes_heightfield(grid, 10, 0.3, 0.9, 5, 7);
  EXPECT_EQ(boxes.heights, boxes_heightfield(grid, 10, 0.3, 0.9, 5, 7).heights);
  EXPECT_NE(boxes.heights, boxes_heightfield(grid, 10, 0.3, 0.9, 5, 8).heights);
  int raised = 0;
  for (double h : boxes.heights) {
    EXPECT_TRUE(h == 0.0 || (h >= 0.3 && h <= 0.9)) << h;
    raised += h > 0.0;
  }
  EXPECT_GT(raised, 0);
  const Heightfield pits = pits_heightfield(grid, 5, 0.7, 4, 9);
  int pit_cells = 0;
  for (double h : pits.heights) {
    EXPECT_TRUE(h == 0.0 || h == -0.7);
    pit_cells += h < 0;
  }
  EXPECT_GT(pit_cells, 0);
  const Heightfield flat = flat_heightfield(grid, 0.4);
  EXPECT_TRUE(
      std::all_of(flat.heights.begin(), flat.heights.end(), [](double h) { return h == 0.4; }));
  EXPECT_EQ(flat.min_point, grid.min_point);
  EXPECT_THROW(flat_heightfield(HeightfieldGrid{0, 3, 0.1, {0, 0}}), std::invalid_argument);
}

TEST(ProceduralTerrain, LedgeCanBeWalkedUnder) {
  const StructureOptions o;
  const TriangleMesh m = overhang_ledge_mesh(o, 1.0, 0.2);
  expect_watertight(m);
  // Under the overhanging part: air below, solid slab above.
  EXPECT_NEAR(winding_number(m, Vector3d(0.5, 0.0, 0.5)), 0.0, 1e-9);
  EXPECT_NEAR(winding_number(m, Vector3d(0.5, 0.0, 1.1)), 1.0, 1e-9);
  EXPECT_NEAR(winding_number(m, Vector3d(0.5, 0.0, -0.2)), 1.0, 1e-9);  // ground slab
  EXPECT_NEAR(winding_number(m, Vector3d(0.5, 0.0, 1.5)), 0.0, 1e-9);
  // Its upper envelope fills the gap: the ledge top stands where the air was.
  const Heightfield env =
      upper_envelope_heightfield(m, HeightfieldGrid{60, 40, 0.1, {-2.95, -1.95}}, -1.0);
  EXPECT_DOUBLE_EQ(env.height(34, 19), 1.2);  // cell centred at (0.45, -0.05)
  EXPECT_DOUBLE_EQ(env.height(55, 19), 0.0);  // open ground
}

TEST(ProceduralTerrain, TunnelAndBridgeHaveOpenSpaceInside) {
  const StructureOptions o;
  const TriangleMesh tunnel = tunnel_mesh(o, 1.2, 1.5, 2.2);
  expect_watertight(tunnel);
  EXPECT_NEAR(winding_number(tunnel, Vector3d(0.0, 0.0, 0.7)), 0.0, 1e-9);  // in the tunnel
  EXPECT_NEAR(winding_number(tunnel, Vector3d(0.0, 1.0, 0.7)), 1.0, 1e-9);  // beside it
  EXPECT_NEAR(winding_number(tunnel, Vector3d(0.0, 0.0, 1.9)), 1.0, 1e-9);  // its roof
  // Its floor: the ground slab stays under the tunnel, solid just below z = 0.
  EXPECT_NEAR(winding_number(tunnel, Vector3d(0.0, 0.0, -0.05)), 1.0, 1e-9);
  EXPECT_NEAR(winding_number(tunnel, Vector3d(1.0, 0.3, -0.3)), 1.0, 1e-9);
  EXPECT_NEAR(winding_number(tunnel, Vector3d(0.0, 0.0, 0.05)), 0.0, 1e-9);
  const TriangleMesh bridge = bridge_mesh(o, 1.2, 0.2, 1.5);
  expect_watertight(bridge);
  EXPECT_NEAR(winding_number(bridge, Vector3d(0.0, 0.0, 0.6)), 0.0, 1e-9);   // under the deck
  EXPECT_NEAR(winding_number(bridge, Vector3d(0.0, 0.0, 1.3)), 1.0, 1e-9);   // the deck
  EXPECT_NEAR(winding_number(bridge, Vector3d(-1.8, 0.0, 0.6)), 1.0, 1e-9);  // an abutment
}

TEST(ProceduralTerrain, BumpyBlockHitsTheTriangleTarget) {
  for (size_t target : {200u, 5000u, 100000u}) {
    const TriangleMesh m = bumpy_terrain_mesh(10.0, target, 0.5, 2.0, 3);
    expect_watertight(m);
    EXPECT_LE(m.triangles.size(), target);
    EXPECT_GT(m.triangles.size(), 0.9 * target);
    const double v = check_mesh(m).signed_volume;
    EXPECT_GT(v, 100.0 * 1.5);
    EXPECT_LT(v, 100.0 * 2.5);
  }
  const TriangleMesh flat = bumpy_terrain_mesh(1.0, 200, 0.0, 0.5, 1);
  EXPECT_NEAR(check_mesh(flat).signed_volume, 0.5, 1e-12);
}

TEST(ProceduralTerrain, UpperEnvelopeOfABlockyMeshIsTheHeightfield) {
  const HeightfieldGrid grid{16, 11, 0.1, {0.3, -0.2}};
  const Heightfield hf = boxes_heightfield(grid, 8, 0.1, 1.0, 5, 5);
  const Heightfield env = upper_envelope_heightfield(heightfield_to_mesh(hf, 0.4), grid, -5.0);
  EXPECT_EQ(env.heights, hf.heights);
  // Cells the mesh does not reach get the empty height.
  const Heightfield wider = upper_envelope_heightfield(
      heightfield_to_mesh(hf, 0.4), HeightfieldGrid{18, 11, 0.1, {0.3, -0.2}}, -5.0);
  EXPECT_EQ(wider.height(17, 4), -5.0);
  EXPECT_EQ(wider.height(3, 4), hf.height(3, 4));
}

}  // namespace
}  // namespace motionopt
