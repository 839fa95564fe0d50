// GCC 12 reports a false -Wmaybe-uninitialized inside OpenMesh's property vectors
// (OpenMesh::PropertyT<Vec2f>::push_back); nothing of ours is affected.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "geometry/mesh_io.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <stdexcept>

#include "geometry/mesh_file_precheck.h"

// MeshIO has to be included before the mesh kernels.
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

namespace motionopt {
namespace {

struct DoubleTraits : public OpenMesh::DefaultTraits {
  typedef OpenMesh::Vec3d Point;
  typedef OpenMesh::Vec3d Normal;
};
using PolyMesh = OpenMesh::PolyMesh_ArrayKernelT<DoubleTraits>;

std::string lower_extension(const std::string& path) {
  const size_t dot = path.find_last_of('.');
  const size_t slash = path.find_last_of("/\\");
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

TriangleMesh load_mesh(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext != "obj" && ext != "ply" && ext != "stl" && ext != "off") {
    throw std::runtime_error(path + ": unsupported mesh file extension '" + ext +
                             "' (expected .obj, .ply, .stl or .off)");
  }
  if (!std::ifstream(path).good()) throw std::runtime_error(path + ": cannot open mesh file");
  const MeshFileDeclared declared = precheck_mesh_file(path, ext);
  PolyMesh poly;
  OpenMesh::IO::Options options;
  try {
    if (!OpenMesh::IO::read_mesh(poly, path, options)) {
      throw std::runtime_error(path + ": could not parse the mesh file");
    }
  } catch (const std::bad_alloc&) {
    throw std::runtime_error(path + ": out of memory while reading the mesh file");
  }
  // The reader may add vertices (to split non-manifold edges) but never drops one we count.
  if (declared.vertices >= 0 && static_cast<int64_t>(poly.n_vertices()) < declared.vertices) {
    throw std::runtime_error(path + ": the file declares " + std::to_string(declared.vertices) +
                             " vertices but only " + std::to_string(poly.n_vertices()) +
                             " could be read (a coordinate that is not a number, or a truncated file)");
  }
  TriangleMesh mesh;
  mesh.source = path;
  mesh.vertices.reserve(poly.n_vertices());
  for (const auto& v : poly.vertices()) {
    const OpenMesh::Vec3d& p = poly.point(v);
    const Eigen::Vector3d q(p[0], p[1], p[2]);
    if (!q.allFinite()) {
      throw std::runtime_error(path + ": vertex " + std::to_string(v.idx()) +
                               " has a coordinate that is not a finite number");
    }
    mesh.vertices.push_back(q);
  }
  for (const auto& f : poly.faces()) {
    std::vector<int> ids;
    for (const auto& v : poly.fv_range(f)) ids.push_back(v.idx());
    for (size_t k = 1; k + 1 < ids.size(); ++k)
      mesh.triangles.emplace_back(ids[0], ids[k], ids[k + 1]);
  }
  if (mesh.triangles.empty()) {
    throw std::runtime_error(path + ": mesh has no faces (" + std::to_string(mesh.vertices.size()) +
                             " vertices); a terrain or geom mesh needs triangles");
  }
  return mesh;
}

void save_mesh(const TriangleMesh& mesh, const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext != "obj" && ext != "ply") {
    throw std::runtime_error(path + ": cannot write mesh extension '" + ext +
                             "' (expected .obj or .ply)");
  }
  // Written by hand (not through OpenMesh) so that any mesh, manifold or not, survives.
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out.precision(17);
  if (ext == "obj") {
    out << "# motionopt " << (mesh.source.empty() ? "mesh" : mesh.source) << "\n";
    for (const Eigen::Vector3d& v : mesh.vertices) {
      out << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    }
    for (const Eigen::Vector3i& t : mesh.triangles) {
      out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
    }
  } else {
    out << "ply\nformat ascii 1.0\ncomment motionopt\nelement vertex " << mesh.vertices.size()
        << "\nproperty double x\nproperty double y\nproperty double z\nelement face "
        << mesh.triangles.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
    for (const Eigen::Vector3d& v : mesh.vertices) {
      out << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    }
    for (const Eigen::Vector3i& t : mesh.triangles) {
      out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
    }
  }
  // Buffered bytes reach the disk at close: a full disk shows only there.
  out.close();
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace motionopt
