#include "geometry/mesh_io.h"

#include <Eigen/Geometry>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "geometry/mesh_check.h"
#include "geometry/mesh_file_extension.h"
#include "geometry/mesh_soup.h"

namespace motionopt {
namespace {

// STL lists three corners per facet: corners at equal positions become one vertex, in the
// order they first appear, so that neighbouring facets share edges.
void weld_stl_corners(TriangleMesh& mesh) {
  const std::vector<int> first = weld_by_position(mesh);
  std::vector<int> id_of(mesh.vertices.size());
  std::vector<Eigen::Vector3d> welded;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (first[i] == static_cast<int>(i)) {
      id_of[i] = static_cast<int>(welded.size());
      welded.push_back(mesh.vertices[i]);
    } else {
      id_of[i] = id_of[first[i]];
    }
  }
  for (Eigen::Vector3i& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) t[k] = id_of[t[k]];
  mesh.vertices = std::move(welded);
}

}  // namespace

TriangleMesh load_mesh(const std::string& path, MeshLoadNotes* notes) {
  const std::string ext = readable_mesh_extension(path);
  MeshSoup soup;
  try {
    soup = read_mesh_soup(path, SoupFaces::kEvery);
  } catch (const std::bad_alloc&) {
    throw std::runtime_error(path + ": out of memory while reading the mesh file");
  }
  if (ext == "stl") weld_stl_corners(soup.mesh);
  if (notes) notes->faces = soup.stats;
  return std::move(soup.mesh);
}

void save_binary_stl(const TriangleMesh& mesh, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  std::string header = "binary STL by motionopt";
  header.resize(80, ' ');
  out.write(header.data(), 80);
  auto put_u32 = [&](uint32_t v) {
    const char b[4] = {char(v & 0xff), char((v >> 8) & 0xff), char((v >> 16) & 0xff),
                       char((v >> 24) & 0xff)};
    out.write(b, 4);
  };
  auto put_f32 = [&](double x) {
    const float f = static_cast<float>(x);
    uint32_t bits;
    std::memcpy(&bits, &f, 4);
    put_u32(bits);
  };
  put_u32(static_cast<uint32_t>(mesh.triangles.size()));
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d n = (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a);
    const Eigen::Vector3d unit = n.norm() > 0.0 ? Eigen::Vector3d(n.normalized()) : n;
    for (int k = 0; k < 3; ++k) put_f32(unit[k]);
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) put_f32(mesh.vertices[t[c]][k]);
    out.write("\0\0", 2);
  }
  out.close();
  if (!out) throw std::runtime_error(path + ": write failed");
}

void save_mesh(const TriangleMesh& mesh, const std::string& path) {
  const std::string ext = mesh_file_extension(path);
  if (ext != "obj" && ext != "ply" && ext != "stl") {
    throw std::runtime_error(path + ": cannot write mesh extension '" + ext +
                             "' (expected .obj, .ply or .stl)");
  }
  if (ext == "stl") {
    save_binary_stl(mesh, path);
    return;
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
