#include "geometry/terrain.h"

#include <gtest/gtest.h>

#include <cmath>

#include "geometry/heightfield_mesh.h"
#include "geometry/mesh_check.h"
#include "geometry/procedural_terrain.h"

namespace motionopt {
namespace {

TEST(Terrain, FromHeightfieldKeepsItAndBuildsTheClosedMesh) {
  const Heightfield hf = boxes_heightfield(HeightfieldGrid{12, 10, 0.1, {0, 0}}, 5, 0.1, 0.5, 4, 1);
  const Terrain t = terrain_from_heightfield(hf, 0.5);
  ASSERT_TRUE(t.heightfield.has_value());
  EXPECT_EQ(t.heightfield->heights, hf.heights);
  EXPECT_EQ(t.source, "heightfield 12 x 10");
  EXPECT_TRUE(check_mesh(t.mesh).watertight());
  EXPECT_EQ(t.mesh.triangles.size(), heightfield_to_mesh(hf, 0.5).triangles.size());
  Heightfield bad = hf;
  bad.dx = -1;
  EXPECT_THROW(terrain_from_heightfield(bad), std::invalid_argument);
}

TEST(Terrain, FromMeshValidates) {
  const Terrain t = terrain_from_mesh(bridge_mesh(StructureOptions{}));
  EXPECT_FALSE(t.heightfield.has_value());
  EXPECT_EQ(t.source, "bridge_mesh");
  EXPECT_EQ(t.mesh.source, "bridge_mesh");
  EXPECT_THROW(terrain_from_mesh(TriangleMesh{}), std::invalid_argument);
  TriangleMesh broken = bridge_mesh(StructureOptions{});
  broken.triangles[0][0] = 100000;
  broken.source = "broken.obj";
  try {
    terrain_from_mesh(broken);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("broken.obj"), std::string::npos);
  }
}

}  // namespace
}  // namespace motionopt
