#include "geometry/mesh_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "geometry/heightfield_mesh.h"
#include "geometry/mesh_check.h"
#include "geometry/procedural_terrain.h"

namespace motionopt {
namespace {

std::string temp_path(const std::string& name) {
  return std::string(MOTIONOPT_BINARY_DIR) + "/mesh_io_test_" + name;
}

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = temp_path(name);
  std::ofstream(path) << text;
  return path;
}

void expect_error_naming_file(const std::string& path, const std::string& what) {
  try {
    load_mesh(path);
    FAIL() << "no error for " << path;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

TEST(MeshIo, ObjAndPlyRoundTripAClosedMesh) {
  const TriangleMesh mesh = heightfield_to_mesh(
      random_heightfield(HeightfieldGrid{5, 4, 0.1, {0.1, 0.2}}, 0.0, 1.0, 1), 0.3);
  for (const std::string ext : {"obj", "ply"}) {
    const std::string path = temp_path("roundtrip." + ext);
    save_mesh(mesh, path);
    const TriangleMesh back = load_mesh(path);
    ASSERT_EQ(back.vertices.size(), mesh.vertices.size()) << ext;
    ASSERT_EQ(back.triangles.size(), mesh.triangles.size()) << ext;
    double worst = 0.0;
    for (size_t k = 0; k < mesh.vertices.size(); ++k) {
      worst = std::max(worst, (back.vertices[k] - mesh.vertices[k]).norm());
    }
    EXPECT_EQ(worst, 0.0) << ext;  // 17 significant digits, read back in double precision
    const MeshReport r = check_mesh(back);
    EXPECT_TRUE(r.watertight()) << ext << ": " << r.summary();
    EXPECT_NEAR(r.signed_volume, mesh_signed_volume(mesh), 1e-5);
    EXPECT_EQ(back.source, path);
    std::remove(path.c_str());
  }
}

TEST(MeshIo, PolygonsAreTriangulatedAndOffAndStlRead) {
  // A unit square pyramid: one quad base and four triangles.
  const std::string off = write_file("pyramid.off",
                                     "OFF\n5 5 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 1\n"
                                     "4 0 3 2 1\n3 0 1 4\n3 1 2 4\n3 2 3 4\n3 3 0 4\n");
  TriangleMesh m = load_mesh(off);
  EXPECT_EQ(m.triangles.size(), 6u);
  MeshReport r = check_mesh(m);
  EXPECT_TRUE(r.watertight()) << r.summary();
  EXPECT_NEAR(r.signed_volume, 1.0 / 3.0, 1e-6);

  const std::string stl = write_file("tet.stl",
                                     "solid t\n"
                                     "facet normal 0 0 -1\nouter loop\nvertex 0 0 0\nvertex 0 1 "
                                     "0\nvertex 1 0 0\nendloop\nendfacet\n"
                                     "facet normal 0 -1 0\nouter loop\nvertex 0 0 0\nvertex 1 0 "
                                     "0\nvertex 0 0 1\nendloop\nendfacet\n"
                                     "facet normal -1 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0 "
                                     "1\nvertex 0 1 0\nendloop\nendfacet\n"
                                     "facet normal 1 1 1\nouter loop\nvertex 1 0 0\nvertex 0 1 "
                                     "0\nvertex 0 0 1\nendloop\nendfacet\n"
                                     "endsolid t\n");
  m = load_mesh(stl);
  EXPECT_EQ(m.triangles.size(), 4u);
  r = check_mesh(m);
  EXPECT_TRUE(r.watertight()) << r.summary();  // STL corners are welded into shared vertices
  EXPECT_NEAR(r.signed_volume, 1.0 / 6.0, 1e-6);
}

TEST(MeshIo, ClearErrors) {
  expect_error_naming_file(temp_path("missing.obj"), "cannot open");
  expect_error_naming_file(write_file("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"), "no faces");
  expect_error_naming_file(write_file("mesh.xyz", "hello"), "unsupported");
  // Binary PLY, so that the NaN reaches the reader as a number.
  {
    const std::string path = temp_path("nan.ply");
    std::ofstream out(path, std::ios::binary);
    out << "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
           "property float y\nproperty float z\nelement face 1\n"
           "property list uchar int vertex_indices\nend_header\n";
    const float coords[9] = {0, 0, 0, std::nanf(""), 0, 0, 0, 1, 0};
    out.write(reinterpret_cast<const char*>(coords), sizeof coords);
    const unsigned char three = 3;
    const int ids[3] = {0, 1, 2};
    out.write(reinterpret_cast<const char*>(&three), 1);
    out.write(reinterpret_cast<const char*>(ids), sizeof ids);
    out.close();
    expect_error_naming_file(path, "not a finite number");
  }
  EXPECT_THROW(save_mesh(TriangleMesh{}, temp_path("out.off")), std::runtime_error);
}

TEST(MeshIo, SaveReportsAWriteThatFailsAtClose) {
  // /dev/full takes the open and the buffered writes and fails the flush (ENOSPC).
  const std::string path = temp_path("full.obj");
  std::remove(path.c_str());
  if (!std::ifstream("/dev/full").good() || symlink("/dev/full", path.c_str()) != 0)
    GTEST_SKIP() << "no /dev/full";
  const TriangleMesh mesh = heightfield_to_mesh(
      random_heightfield(HeightfieldGrid{2, 2, 0.1, {0.0, 0.0}}, 0.0, 1.0, 1), 0.3);
  try {
    save_mesh(mesh, path);
    ADD_FAILURE() << "no error writing to /dev/full";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": write failed"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace motionopt
