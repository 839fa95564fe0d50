// libFuzzer target for terrain/geom mesh files: the first byte picks the format (OBJ, PLY,
// STL, OFF), the rest is the file. Any input either loads into a mesh whose vertices are
// finite and whose triangles index them, or gives a runtime_error; through a real file, as
// users' meshes come.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>

#include "geometry/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* extensions[] = {"obj", "ply", "stl", "off"};
  const std::string path =
      "/tmp/motionopt-mesh-fuzz-" + std::to_string(::getpid()) + "." + extensions[data[0] % 4];
  {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  try {
    const motionopt::TriangleMesh mesh = motionopt::load_mesh(path);
    for (const Eigen::Vector3d& v : mesh.vertices) {
      if (!v.allFinite()) std::abort();
    }
    const int n = static_cast<int>(mesh.vertices.size());
    for (const Eigen::Vector3i& t : mesh.triangles) {
      if (t.minCoeff() < 0 || t.maxCoeff() >= n) std::abort();
    }
  } catch (const std::runtime_error&) {
  }
  std::remove(path.c_str());
  return 0;
}
