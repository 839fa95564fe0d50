// GCC 12 reports a false -Wmaybe-uninitialized inside OpenMesh's property vectors
// (OpenMesh::PropertyT<Vec2f>::push_back); nothing of ours is affected.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "geometry/mesh_io.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "geometry/mesh_file_extension.h"
#include "geometry/mesh_file_precheck.h"

// MeshIO has to be included before the mesh kernels.
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

namespace motionopt {
namespace {

struct DoubleTraits : public OpenMesh::DefaultTraits {
  typedef OpenMesh::Vec3d Point;
  typedef OpenMesh::Vec3d Normal;
};
using PolyMesh = OpenMesh::PolyMesh_ArrayKernelT<DoubleTraits>;

// While alive, OpenMesh's omerr/omlog/omout write into `captured` instead of the terminal
// (their default targets are std::cerr and std::cout). One reader at a time: the streams
// are global.
class CapturedOpenMeshStreams {
 public:
  CapturedOpenMeshStreams() : lock_(mutex()) {
    for (OpenMesh::mostream* s : {&omerr(), &omlog(), &omout()}) {
      const bool had_cerr = s->disconnect(std::cerr);
      const bool had_cout = s->disconnect(std::cout);
      s->connect(captured);
      streams_.push_back({s, had_cerr, had_cout});
    }
  }
  ~CapturedOpenMeshStreams() {
    for (const Stream& s : streams_) {
      s.stream->flush();
      s.stream->disconnect(captured);
      if (s.had_cerr) s.stream->connect(std::cerr);
      if (s.had_cout) s.stream->connect(std::cout);
    }
  }
  std::ostringstream captured;

 private:
  struct Stream {
    OpenMesh::mostream* stream;
    bool had_cerr, had_cout;
  };
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;
  std::vector<Stream> streams_;
};

int count_lines(const std::string& text) {
  int lines = 0;
  for (size_t i = 0; i < text.size(); ++i)
    if (text[i] == '\n' || (i + 1 == text.size())) ++lines;
  return lines;
}

}  // namespace

TriangleMesh load_mesh(const std::string& path, MeshLoadNotes* notes) {
  const std::string ext = readable_mesh_extension(path);
  if (!std::ifstream(path).good()) throw std::runtime_error(path + ": cannot open mesh file");
  const MeshFileDeclared declared = precheck_mesh_file(path, ext);
  PolyMesh poly;
  OpenMesh::IO::Options options;
  std::string library_messages;
  try {
    CapturedOpenMeshStreams capture;
    bool read = false;
    try {
      read = OpenMesh::IO::read_mesh(poly, path, options);
    } catch (const std::bad_alloc&) {
      throw std::runtime_error(path + ": out of memory while reading the mesh file");
    }
    capture.captured.flush();
    library_messages = capture.captured.str();
    if (!read) {
      const std::string first = library_messages.substr(0, library_messages.find('\n'));
      throw std::runtime_error(path + ": could not parse the mesh file" +
                               (first.empty() ? std::string() : " (OpenMesh: " + first + ")"));
    }
  } catch (const std::bad_alloc&) {
    throw std::runtime_error(path + ": out of memory while reading the mesh file");
  }
  if (notes) {
    notes->library_lines = count_lines(library_messages);
    notes->first_library_line = library_messages.substr(0, library_messages.find('\n'));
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
