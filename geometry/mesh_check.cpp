#include "geometry/mesh_check.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <sstream>
#include <unordered_map>
#include <vector>

namespace motionopt {
namespace {

bool valid_triangle(const Eigen::Vector3i& t, std::size_t num_vertices) {
  for (int k = 0; k < 3; ++k) {
    if (t[k] < 0 || static_cast<std::size_t>(t[k]) >= num_vertices) return false;
  }
  return true;
}

}  // namespace

double mesh_signed_volume(const TriangleMesh& mesh) {
  double six_volume = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    if (!valid_triangle(t, mesh.vertices.size())) continue;
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    six_volume += a.dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]]));
  }
  return six_volume / 6.0;
}

MeshReport check_mesh(const TriangleMesh& mesh) {
  MeshReport r;
  r.num_vertices = mesh.vertices.size();
  r.num_triangles = mesh.triangles.size();
  for (const Eigen::Vector3d& v : mesh.vertices) {
    if (!v.allFinite()) ++r.non_finite_vertices;
  }
  // Each undirected edge as (low, high, direction): sorting groups the uses of an edge.
  struct EdgeUse {
    std::int64_t key;
    int direction;  // +1 when traversed low -> high
    bool operator<(const EdgeUse& o) const { return key < o.key; }
  };
  std::vector<EdgeUse> uses;
  uses.reserve(3 * mesh.triangles.size());
  std::vector<char> referenced(mesh.vertices.size(), 0);
  const std::int64_t n = static_cast<std::int64_t>(mesh.vertices.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    if (!valid_triangle(t, mesh.vertices.size())) {
      ++r.invalid_indices;
      continue;
    }
    for (int k = 0; k < 3; ++k) referenced[t[k]] = 1;
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const double area2 = (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a).norm();
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || area2 == 0.0) ++r.degenerate_triangles;
    for (int k = 0; k < 3; ++k) {
      const std::int64_t u = t[k], v = t[(k + 1) % 3];
      if (u == v) continue;
      uses.push_back({std::min(u, v) * n + std::max(u, v), u < v ? 1 : -1});
    }
  }
  r.unreferenced_vertices =
      static_cast<std::size_t>(std::count(referenced.begin(), referenced.end(), 0));
  std::sort(uses.begin(), uses.end());
  for (std::size_t begin = 0; begin < uses.size();) {
    std::size_t end = begin;
    int direction_sum = 0;
    while (end < uses.size() && uses[end].key == uses[begin].key)
      direction_sum += uses[end++].direction;
    const std::size_t count = end - begin;
    ++r.num_edges;
    if (count == 1) {
      ++r.boundary_edges;
    } else if (count > 2) {
      ++r.non_manifold_edges;
    } else if (direction_sum != 0) {
      ++r.inconsistent_edges;
    }
    begin = end;
  }
  r.signed_volume = mesh_signed_volume(mesh);
  return r;
}

std::vector<int> weld_by_position(const TriangleMesh& mesh) {
  struct Hash {
    std::size_t operator()(const std::array<double, 3>& x) const {
      std::uint64_t h = 1469598103934665603ull;
      for (double d : x) {
        std::uint64_t bits;
        std::memcpy(&bits, &d, sizeof(bits));
        h = (h ^ bits) * 1099511628211ull;
      }
      return static_cast<std::size_t>(h);
    }
  };
  std::unordered_map<std::array<double, 3>, int, Hash> ids;
  std::vector<int> out(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d& v = mesh.vertices[i];
    const std::array<double, 3> key{v.x() + 0.0, v.y() + 0.0, v.z() + 0.0};
    out[i] = ids.emplace(key, static_cast<int>(i)).first->second;
  }
  return out;
}

std::vector<int> triangle_components(const TriangleMesh& mesh, const std::vector<int>& welded) {
  std::vector<int> parent(welded.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const Eigen::Vector3i& t : mesh.triangles)
    for (int k = 1; k < 3; ++k) {
      const int a = root(welded[t[0]]), b = root(welded[t[k]]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  std::vector<int> number(welded.size(), -1), out;
  out.reserve(mesh.triangles.size());
  int count = 0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    int& n = number[root(welded[t[0]])];
    if (n < 0) n = count++;
    out.push_back(n);
  }
  return out;
}

MeshReport check_mesh_by_position(const TriangleMesh& mesh) {
  const std::vector<int> welded = weld_by_position(mesh);
  TriangleMesh by_position;
  by_position.vertices = mesh.vertices;
  by_position.triangles = mesh.triangles;
  for (Eigen::Vector3i& t : by_position.triangles)
    for (int k = 0; k < 3; ++k)
      if (t[k] >= 0 && static_cast<std::size_t>(t[k]) < welded.size()) t[k] = welded[t[k]];
  MeshReport r = check_mesh(by_position);
  // Welded copies are not unreferenced vertices of the file.
  r.unreferenced_vertices = check_mesh(mesh).unreferenced_vertices;
  return r;
}

std::string MeshReport::summary() const {
  std::ostringstream s;
  s << num_vertices << " vertices, " << num_triangles << " triangles, " << num_edges
    << " edges; boundary edges " << boundary_edges << ", non-manifold edges " << non_manifold_edges
    << ", inconsistently oriented edges " << inconsistent_edges << ", degenerate triangles "
    << degenerate_triangles << ", invalid indices " << invalid_indices << ", non-finite vertices "
    << non_finite_vertices << ", unreferenced vertices " << unreferenced_vertices
    << ", signed volume " << signed_volume;
  return s.str();
}

}  // namespace motionopt
