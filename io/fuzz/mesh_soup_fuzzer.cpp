// libFuzzer target for the character mesh soup reader (geometry/mesh_soup.h), our own STL,
// OBJ, PLY and OFF parsers: the first byte picks the format, the rest is the file. Any input
// either reads into a soup whose vertices are finite, whose triangles index them and whose
// counts add up, or gives a runtime_error.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>

#include "geometry/mesh_soup.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* extensions[] = {"obj", "ply", "stl", "off"};  // as mesh_corpus
  const std::string path =
      "/tmp/motionopt-soup-fuzz-" + std::to_string(::getpid()) + "." + extensions[data[0] % 4];
  {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  try {
    const motionopt::MeshSoup soup = motionopt::read_mesh_soup(path);
    for (const Eigen::Vector3d& v : soup.mesh.vertices)
      if (!v.allFinite()) std::abort();
    const int n = static_cast<int>(soup.mesh.vertices.size());
    for (const Eigen::Vector3i& t : soup.mesh.triangles)
      if (t.minCoeff() < 0 || t.maxCoeff() >= n) std::abort();
    if (soup.stats.kept() != static_cast<int64_t>(soup.mesh.triangles.size()) ||
        soup.stats.kept() <= 0)
      std::abort();
  } catch (const std::runtime_error&) {
  }
  std::remove(path.c_str());
  return 0;
}
