// Non-manifold terrain files (tests/common/sloppy_meshes.h) read as they are (every face kept,
// geometry/mesh_io.h) on every mesh backend: the sign of the solid a person means away from
// the surface, and outside the exact distance to the faces that bound it.
#include "tests/common/sloppy_meshes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "geometry/mesh_io.h"
#include "geometry/sdf_factory.h"
#include "geometry/terrain.h"

namespace motionopt {
namespace {

struct Errors {
  int points = 0, inside = 0, wrong_signs = 0;
  double outside_max = 0.0;
};

// Points farther than `margin` from the surface and away from the defect.
Errors compare(const SignedDistance& sdf, const testing::SloppyMesh& m, double margin) {
  Errors e;
  for (const Eigen::Vector3d& p : testing::random_points(m.lo, m.hi, 1500, 17)) {
    if (m.near_defect(p)) continue;
    const double expected = testing::expected_signed_distance(m, p);
    if (std::abs(expected) <= margin) continue;
    const double v = sdf.value(p);
    ++e.points;
    e.inside += expected < 0;
    e.wrong_signs += (v < 0) != (expected < 0);
    if (expected > 0) e.outside_max = std::max(e.outside_max, std::abs(v - expected));
  }
  return e;
}

std::string temp_path(const std::string& name) {
  return std::string(MOTIONOPT_BINARY_DIR) + "/sloppy_meshes_test_" + name;
}

TEST(SloppyMeshes, EveryFaceIsReadAndEveryBackendSignsTheSolidMeant) {
  const double voxel = 0.02;
  for (const testing::SloppyMesh& m : testing::sloppy_meshes()) {
    for (const std::string ext : {"obj", "stl", "ply"}) {
      const std::string path = temp_path(std::to_string(m.mesh.triangles.size()) + "." + ext);
      save_mesh(m.mesh, path);
      const Terrain terrain = terrain_from_mesh(load_mesh(path));
      ASSERT_EQ(terrain.mesh.triangles.size(), m.mesh.triangles.size()) << m.name << " " << ext;
      for (const std::string backend : {"embree", "mesh-exact", "vdb"}) {
        SdfOptions o;
        o.backend = backend;
        o.voxel_size = voxel;
        const auto sdf = make_signed_distance(terrain, o);
        const bool grid = backend == "vdb";
        const Errors e = compare(*sdf, m, grid ? voxel : 1e-3);
        std::printf("%-32s %s %-10s %d points (%d inside): %d wrong signs, outside max %.2e m\n",
                    m.name.c_str(), ext.c_str(), backend.c_str(), e.points, e.inside, e.wrong_signs,
                    e.outside_max);
        EXPECT_GT(e.inside, 50) << m.name;
        EXPECT_EQ(e.wrong_signs, 0) << m.name << " " << ext << " " << backend;
        // The file's float32 (STL) moves the fins by ~1e-8 m.
        EXPECT_LT(e.outside_max, grid           ? voxel
                                 : ext == "stl" ? 1e-7
                                                : 1e-9)
            << m.name << " " << ext << " " << backend;
      }
    }
  }
}

// terrain_report says what is odd about each file, in our words.
TEST(SloppyMeshes, ReportSaysWhatIsOdd) {
  const std::vector<testing::SloppyMesh> meshes = testing::sloppy_meshes();
  const char* expected[] = {"edges shared by more than two faces", "2 repeated", "3 open edges",
                            "edges shared by more than two faces"};
  ASSERT_EQ(meshes.size(), 4u);
  for (std::size_t k = 0; k < meshes.size(); ++k) {
    SdfOptions o;
    o.backend = "embree";
    const std::string report = make_signed_distance(terrain_from_mesh(meshes[k].mesh), o)->report();
    EXPECT_NE(report.find(expected[k]), std::string::npos) << meshes[k].name << ": " << report;
  }
}

}  // namespace
}  // namespace motionopt
