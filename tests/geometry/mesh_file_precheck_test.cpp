#include "geometry/mesh_file_precheck.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "geometry/mesh_io.h"

namespace motionopt {
namespace {

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = std::string(MOTIONOPT_BINARY_DIR) + "/mesh_precheck_test_" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// load_mesh runs the precheck: the error names the file and what is wrong.
void expect_load_error(const std::string& path, const std::string& what) {
  try {
    load_mesh(path);
    FAIL() << "no error for " << path;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

const char* kTetrahedron =
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

TEST(MeshFilePrecheck, ValidObjCountsItsVertexLines) {
  const std::string text = std::string("# comment\nvn 0 0 1\n  ") + kTetrahedron +
                           "f -4/1/1 -3//2 -1 # relative, with texture and normal slots\n";
  EXPECT_EQ(precheck_mesh_file(write_file("ok.obj", text), "obj").vertices, 4);
  EXPECT_EQ(load_mesh(write_file("ok2.obj", kTetrahedron)).vertices.size(), 4u);
}

// OpenMesh skips a "nan" vertex line, which shifted every later index: now an error.
TEST(MeshFilePrecheck, ObjVertexThatIsNotFiniteNamesTheLine) {
  expect_load_error(write_file("nan.obj", "v 0 0 0\nv nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 3 4\n"),
                    "line 2: vertex coordinate 'nan' is not a finite number");
  expect_load_error(write_file("inf.obj", "v 0 0 1e999\n"), "line 1: vertex coordinate");
  expect_load_error(write_file("short.obj", "v 0 0\n"), "line 1: a vertex needs three coordinates");
  expect_load_error(write_file("word.obj", "v 0 x 0\n"), "'x' is not a number");
}

// OpenMesh left such faces out (printing to stderr): now an error naming the corner.
TEST(MeshFilePrecheck, ObjFaceIndicesMustNameEarlierVertices) {
  expect_load_error(write_file("big.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999\n"),
                    "line 4: face corner '99999' names no vertex (3 defined before this line)");
  expect_load_error(write_file("neg.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -5 2 3\n"),
                    "face corner '-5' names no vertex");
  expect_load_error(write_file("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 2 3\n"),
                    "face corner '0'");
  expect_load_error(write_file("fwd.obj", "f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"), "line 1:");
  expect_load_error(write_file("two.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n"),
                    "line 3: a face needs at least three vertices");
}

// A header declaring a billion vertices made OpenMesh allocate them (std::bad_alloc).
TEST(MeshFilePrecheck, PlyAndOffHeadersMayNotDeclareMoreThanTheFileHolds) {
  expect_load_error(write_file("huge.ply",
                               "ply\nformat ascii 1.0\nelement vertex 999999999\n"
                               "property float x\nend_header\n1\n"),
                    "line 3: the header (up to element 'vertex') declares 999999999 entries");
  expect_load_error(write_file("nohead.ply", "ply\nformat ascii 1.0\nelement vertex 3\n"),
                    "no 'end_header'");
  expect_load_error(write_file("neg.ply", "ply\nformat ascii 1.0\nelement vertex -3\nend_header\n"),
                    "element 'vertex' count '-3' is not a count");
  expect_load_error(
      write_file("slash.ply", "ply\nformat ascii 1.0\nelement vertex/3\nend_header\n"),
      "line 3: expected 'element <name> <count>'");
  expect_load_error(write_file("junk.ply", "ply\nformat ascii 1.0\nelemnt vertex 3\nend_header\n"),
                    "is not a PLY header line");
  expect_load_error(write_file("version.ply",
                               "ply\nformat ascii u\x1e"
                               "0\nelement vertex 3\nend_header\n"),
                    "line 2: expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
  const std::string nul_count("ply\nformat ascii 1.0\nelement vertex \0D4\nend_header\n", 51);
  expect_load_error(write_file("nul.ply", nul_count), "line 3: element 'vertex' count");
  expect_load_error(write_file("orphan.ply", "ply\nformat ascii 1.0\nproperty int r\nend_header"),
                    "line 3: a property before any 'element' line");
  expect_load_error(
      write_file("prop.ply",
                 "ply\nformat ascii 1.0\nelement vertex 3\nproperty flot x\nend_header\n"),
      "line 4: expected 'property <type> <name>'");
  expect_load_error(write_file("comment.off", "OFF\n# c\n4 4 0\n"),
                    "line 2: a '#' comment: the OFF reader (OpenMesh) does not skip comments");
  expect_load_error(write_file("huge.off", "OFF\n\n999999999 1 0\n0 0 0\n"),
                    "declares 1000000000 entries");
  expect_load_error(write_file("bad.off", "OFX\n3 1 0\n"), "expected the OFF keyword");
  expect_load_error(write_file("vt.off", "OFF\v4 4 \xd0\n"), "line 1: expected the OFF keyword");
  expect_load_error(write_file("two.off", "OFF\n4 4\n"),
                    "line 2: expected '<vertices> <faces> <edges>'");
  const std::string head = "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
  expect_load_error(write_file("corners.off", head + "3 0 1 2\n66666666621\n"),
                    "line 8: a face lists its corner count");
  expect_load_error(write_file("short.off", head + "3 0 1 2\n4 0 1 2\n"),
                    "line 8: a face lists its corner count");
  expect_load_error(write_file("index.off", head + "3 0 1 2\n3 0 1 4\n"),
                    "line 8: vertex index '4' is not below the vertex count 4");
  expect_load_error(write_file("few.off", head + "3 0 1 2\n"),
                    "declares 4 vertices and 2 faces but the file holds 4 and 1");
  expect_load_error(write_file("flat.off", "OFF\n4 1 0\n0 0\n"),
                    "line 3: a vertex needs three coordinates");
  const std::string ok =
      "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  EXPECT_EQ(precheck_mesh_file(write_file("ok.off", ok), "off").vertices, 4);
  EXPECT_EQ(load_mesh(write_file("ok2.off", ok)).triangles.size(), 4u);
}

// ASCII PLY with a "nan" vertex: OpenMesh reads fewer vertices than the header declares.
TEST(MeshFilePrecheck, AVertexTheReaderDropsIsAnError) {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n";  // the fourth vertex and the face are missing
  try {
    load_mesh(write_file("short.ply", ply));
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("short.ply"), std::string::npos) << e.what();
  }
}

// A list's count must fit what follows it: OpenMesh reads that many values past the end.
TEST(MeshFilePrecheck, PlyListCountsMustFitTheirLineOrTheFile) {
  const std::string header =
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  const std::string ascii = "ply\nformat ascii 1.0\n" + header + "0 0 0\n1 0 0\n0 1 0\n";
  EXPECT_EQ(load_mesh(write_file("tri.ply", ascii + "3 0 1 2\n")).triangles.size(), 1u);
  expect_load_error(write_file("long.ply", ascii + "30000000000000000000000 0 1\n"),
                    "element 'face' #0: list count '30000000000000000000000' is not a count");
  expect_load_error(write_file("four.ply", ascii + "4 0 1 2\n"), "element 'face' #0: list count '4'");
  expect_load_error(write_file("novert.ply", "ply\nformat ascii 1.0\n" + header + "0 0 0\n1 0\n"),
                    "element 'vertex' #1: fewer values than its properties");
  auto binary = [&](unsigned char corners) {
    std::string file = "ply\nformat binary_little_endian 1.0\n" + header;
    const float coords[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    file.append(reinterpret_cast<const char*>(coords), sizeof coords);
    file.push_back(static_cast<char>(corners));
    const int ids[3] = {0, 1, 2};
    file.append(reinterpret_cast<const char*>(ids), sizeof ids);
    return file;
  };
  EXPECT_EQ(load_mesh(write_file("tri_bin.ply", binary(3))).triangles.size(), 1u);
  expect_load_error(write_file("long_bin.ply", binary(200)),
                    "element 'face' #0: list count 200 runs past the end of the file");
  std::string cut = binary(3);
  cut.resize(cut.size() - 20);  // inside the vertices
  expect_load_error(write_file("cut_bin.ply", cut), "element 'vertex' #2: the file ends before it");
  expect_load_error(
      write_file("float_count.ply", "ply\nformat ascii 1.0\nelement face 1\n"
                                    "property list float int vertex_indices\nend_header\n"),
      "line 4: expected 'property <type> <name>' or 'property list <integer type>");
}

TEST(MeshFilePrecheck, StlIsLeftToTheReader) {
  EXPECT_EQ(precheck_mesh_file(write_file("x.stl", "solid x\nendsolid x\n"), "stl").vertices, -1);
}

}  // namespace
}  // namespace motionopt
