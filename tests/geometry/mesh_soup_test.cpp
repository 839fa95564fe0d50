#include "geometry/mesh_soup.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>

#include "geometry/mesh_check.h"
#include "geometry/mesh_io.h"

namespace motionopt {
namespace {

std::string temp_path(const std::string& name) {
  return std::string(MOTIONOPT_BINARY_DIR) + "/mesh_soup_test_" + name;
}

std::string write_file(const std::string& name, const std::string& bytes) {
  const std::string path = temp_path(name);
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

void expect_error(const std::string& path, const std::string& what) {
  try {
    read_mesh_soup(path);
    FAIL() << "no error for " << path;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

// Three triangles on one edge (a non-manifold "complex edge"), a bow tie meeting at one
// vertex (a "complex vertex"), a triangle repeated with its corners rotated, and one with
// collinear corners: what CAD exports contain.
TriangleMesh sloppy_cad_mesh() {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0},  {0, -1, 0}, {0, 0, 1},   // fin on edge 0-1
                {2, 0, 0}, {3, 1, 0}, {3, -1, 0}, {1, 1, 1},  {1, -1, 1},  // bow tie at 5
                {5, 0, 0}, {6, 0, 0}, {7, 0, 0}};                          // collinear
  m.triangles = {{0, 1, 2},   {1, 0, 3}, {0, 1, 4},                        // complex edge
                 {5, 6, 7},   {5, 8, 9},                                   // complex vertex
                 {1, 2, 0},                                                // duplicate of the first
                 {10, 11, 12}};                                            // degenerate
  return m;
}

TEST(MeshSoup, KeepsEveryFaceOfANonManifoldBinaryStlAndCountsTheBadOnes) {
  const std::string path = temp_path("cad.stl");
  save_binary_stl(sloppy_cad_mesh(), path);
  testing::internal::CaptureStderr();
  const MeshSoup soup = read_mesh_soup(path);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(soup.stats.faces_in_file, 7);
  EXPECT_EQ(soup.stats.duplicate, 1);
  EXPECT_EQ(soup.stats.degenerate, 1);
  EXPECT_EQ(soup.stats.kept(), 5);
  ASSERT_EQ(soup.mesh.triangles.size(), 5u);
  EXPECT_EQ(soup.mesh.vertices.size(), 21u);  // a soup: three corners per facet
  EXPECT_EQ(soup.mesh.vertices[soup.mesh.triangles[2][2]], Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(describe_soup_problems(soup.stats), "1 degenerate and 1 duplicate of 7 faces left out");
}

TEST(MeshSoup, ReadsAsciiStlObjPlyAndOffAlike) {
  const std::string ascii_stl =
      write_file("a.stl",
                 "solid part\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n"
                 "   vertex 0 1 0\n  endloop\n endfacet\n facet normal 0 0 1\n outer loop\n"
                 "vertex 1 0 0\nvertex 1 1 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid part\n");
  // A quad (fanned into two) and a triangle by negative (relative) indices.
  const std::string obj = write_file(
      "a.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1/1 2/2 3/3 4/4\nv 0 0 1\nf -5 -4 -1\n");
  const std::string ply = write_file(
      "a.ply",
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n");
  const std::string off =
      write_file("a.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
  EXPECT_EQ(read_mesh_soup(ascii_stl).stats.kept(), 2);
  EXPECT_EQ(read_mesh_soup(obj).stats.kept(), 3);
  EXPECT_EQ(read_mesh_soup(ply).stats.kept(), 2);
  EXPECT_EQ(read_mesh_soup(off).stats.kept(), 2);
  const MeshSoup o = read_mesh_soup(obj);
  EXPECT_EQ(o.mesh.triangles[2], Eigen::Vector3i(0, 1, 4));
}

TEST(MeshSoup, ReadsBinaryPlyOfBothByteOrders) {
  for (const bool big : {false, true}) {
    std::string ply = std::string("ply\nformat ") +
                      (big ? "binary_big_endian" : "binary_little_endian") +
                      " 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
                      "property double z\nelement face 1\nproperty list uchar int vertex_indices\n"
                      "end_header\n";
    auto put = [&](const void* p, int n) {
      std::string b(static_cast<const char*>(p), n);
      if (big) std::reverse(b.begin(), b.end());
      ply += b;
    };
    const double coords[9] = {0, 0, 0, 2, 0, 0, 0, 3, 0};
    for (double c : coords) put(&c, 8);
    const unsigned char three = 3;
    put(&three, 1);
    for (int i : {0, 1, 2}) put(&i, 4);
    const MeshSoup soup = read_mesh_soup(write_file(big ? "be.ply" : "le.ply", ply));
    ASSERT_EQ(soup.mesh.triangles.size(), 1u);
    EXPECT_EQ(soup.mesh.vertices[2], Eigen::Vector3d(0, 3, 0));
  }
}

TEST(MeshSoup, MalformedFilesAreOneErrorNamingTheFile) {
  const std::string good = temp_path("good.stl");
  TriangleMesh one;
  one.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  one.triangles = {{0, 1, 2}};
  save_binary_stl(one, good);
  std::ifstream in(good, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_EQ(bytes.size(), 134u);

  // The header counts 2 triangles, the file holds one.
  std::string wrong_count = bytes;
  wrong_count[80] = 2;
  expect_error(write_file("count.stl", wrong_count), "disagrees with its triangle count");
  expect_error(write_file("cut.stl", bytes.substr(0, 120)), "counts 1 triangles (134 bytes)");
  // A NaN coordinate in a binary facet, and in text formats.
  std::string nan_vertex = bytes;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&nan_vertex[84 + 12 + 4], &nan, 4);
  expect_error(write_file("nan.stl", nan_vertex), "facet 0");
  expect_error(write_file("nan.stl", nan_vertex), "not a finite number");
  expect_error(write_file("nan_ascii.stl",
                          "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex nan 0 0\n"
                          "vertex 0 1 0\nendloop\nendfacet\nendsolid x\n"),
               "line 5");
  expect_error(write_file("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"), "line 2");
  // Empty meshes.
  expect_error(write_file("empty.stl", ""), "empty mesh file");
  std::string zero = bytes.substr(0, 84);
  zero[80] = 0;
  expect_error(write_file("zero.stl", zero), "empty mesh");
  expect_error(write_file("nofaces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"), "empty mesh");
  expect_error(write_file("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n"),
               "no face of non-zero area");
  // Truncated text, bad indices, missing files, unknown extensions.
  expect_error(write_file("open.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"),
               "truncated");
  expect_error(write_file("index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"), "line 4");
  expect_error(temp_path("missing.stl"), "cannot open");
  expect_error(write_file("x.dae", "<COLLADA/>"), "unsupported mesh file extension");
}

// Terrain meshes (load_mesh) keep every face of the same file, duplicate and degenerate ones
// too, in every format, and print nothing; STL corners are welded so faces share edges.
TEST(MeshSoup, TerrainReaderKeepsEveryFace) {
  const TriangleMesh cad = sloppy_cad_mesh();
  for (const std::string ext : {"obj", "ply", "stl"}) {
    const std::string path = temp_path("terrain_cad." + ext);
    save_mesh(cad, path);
    MeshLoadNotes notes;
    testing::internal::CaptureStderr();
    testing::internal::CaptureStdout();
    const TriangleMesh mesh = load_mesh(path, &notes);
    EXPECT_EQ(testing::internal::GetCapturedStdout(), "");
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
    ASSERT_EQ(mesh.triangles.size(), cad.triangles.size()) << ext;
    EXPECT_EQ(mesh.vertices.size(), cad.vertices.size()) << ext;
    for (std::size_t t = 0; t < cad.triangles.size(); ++t)
      for (int k = 0; k < 3; ++k)
        EXPECT_EQ(mesh.vertices[mesh.triangles[t][k]], cad.vertices[cad.triangles[t][k]])
            << ext << " face " << t;
    EXPECT_EQ(notes.faces.faces_in_file, 7) << ext;
    EXPECT_EQ(notes.faces.duplicate, 1) << ext;
    EXPECT_EQ(notes.faces.degenerate, 1) << ext;
  }
  // The fin's edge joins its three faces once the STL corners are welded.
  const TriangleMesh stl = load_mesh(temp_path("terrain_cad.stl"));
  EXPECT_EQ(check_mesh(stl).non_manifold_edges, 1u);
}

}  // namespace
}  // namespace motionopt
