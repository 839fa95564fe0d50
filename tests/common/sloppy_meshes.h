// Sloppy and damaged terrain meshes, the way files come: each with the solid a person means
// and where the documented reading may differ from it (near the defect), so tests and
// experiment programs can compare any backend with the expected answer.
//
// - sloppy_meshes(): non-manifold but unambiguous files: two boxes sharing an edge, a box
//   whose top is repeated, a dangling triangle on a corner, a fin on an edge (three faces on
//   one edge). Every sign is expected right away from the surface, vdb's included.
// - damaged_meshes(): open or misoriented files: a terrain sheet with holes, a box with one
//   face missing, a box whose faces are all repeated, a box turned inside out beside a good
//   one. Signs are expected right away from the defect; vdb refuses the open ones.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "geometry/triangle_mesh.h"
#include "tests/common/overlapping_solids.h"
#include "tests/geometry/backends/backend_test_meshes.h"

namespace motionopt::testing {

struct SloppyMesh {
  std::string name;
  TriangleMesh mesh;     // as a file would hold it
  TriangleMesh surface;  // the faces that bound the expected solid (distances outside)
  std::function<bool(const Eigen::Vector3d&)> inside;       // the expected solid
  std::function<bool(const Eigen::Vector3d&)> near_defect;  // where no answer is expected
  Eigen::Vector3d lo, hi;                                   // where to sample
  bool open = false;  // has open edges that bound solid: vdb refuses it
};

// Distance from p to the nearest triangle of `mesh` (brute force).
inline double distance_to_faces(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3i& t : mesh.triangles)
    best = std::min(best, point_triangle_squared_distance(
                              p, mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]));
  return std::sqrt(best);
}

// The expected signed distance: minus inside, the distance to `surface` outside.
inline double expected_signed_distance(const SloppyMesh& m, const Eigen::Vector3d& p) {
  const double d = distance_to_faces(m.surface, p);
  return m.inside(p) ? -d : d;
}

inline bool in_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Vector3d& p) {
  return (p.array() > lo.array()).all() && (p.array() < hi.array()).all();
}

inline double segment_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               const Eigen::Vector3d& p) {
  const Eigen::Vector3d ab = b - a;
  const double s = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + s * ab)).norm();
}

// A triangle (a, b, c) appended with vertices of its own (a file's loose face).
inline void append_triangle(TriangleMesh& m, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                            const Eigen::Vector3d& c) {
  const int base = static_cast<int>(m.vertices.size());
  m.vertices.insert(m.vertices.end(), {a, b, c});
  m.triangles.emplace_back(base, base + 1, base + 2);
}

// The unit box [0, 1]^3 is the solid meant; `mesh` is how the file holds it.
inline SloppyMesh unit_box_case(const std::string& name, TriangleMesh mesh) {
  SloppyMesh m;
  m.name = name;
  m.mesh = std::move(mesh);
  m.mesh.source = name;
  m.surface = box_mesh(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());
  m.inside = [](const Eigen::Vector3d& p) {
    return in_box(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones(), p);
  };
  m.near_defect = [](const Eigen::Vector3d&) { return false; };
  m.lo = Eigen::Vector3d::Constant(-0.5);
  m.hi = Eigen::Vector3d::Constant(1.5);
  return m;
}

// The indices of the unit box's two top triangles (z = 1).
inline std::vector<int> top_triangles(const TriangleMesh& box) {
  std::vector<int> top;
  for (int t = 0; t < static_cast<int>(box.triangles.size()); ++t) {
    const Eigen::Vector3i& tri = box.triangles[t];
    if (box.vertices[tri[0]].z() == 1 && box.vertices[tri[1]].z() == 1 &&
        box.vertices[tri[2]].z() == 1)
      top.push_back(t);
  }
  return top;
}

// The unit box and a triangle of extra faces meeting it; only the box is solid.
inline SloppyMesh box_with_fin(const std::string& name, const Eigen::Vector3d& a,
                               const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  TriangleMesh fin;
  append_triangle(fin, a, b, c);
  TriangleMesh mesh = box_mesh(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());
  append_triangle(mesh, a, b, c);
  SloppyMesh m = unit_box_case(name, mesh);
  // Right beside the fin w is 0.5 less a hair on one side.
  m.near_defect = [fin](const Eigen::Vector3d& p) { return distance_to_faces(fin, p) < 0.01; };
  m.hi = Eigen::Vector3d::Constant(2.0);
  return m;
}

inline std::vector<SloppyMesh> sloppy_meshes() {
  using Eigen::Vector3d;
  std::vector<SloppyMesh> out;
  {
    SloppyMesh m;
    m.name = "two boxes sharing an edge";
    m.mesh = edge_touching_boxes_mesh();
    m.mesh.source = m.name;
    m.surface = m.mesh;
    m.inside = [](const Vector3d& p) {
      return in_box(Vector3d(0, 0, 0), Vector3d(1, 1, 1), p) ||
             in_box(Vector3d(1, 1, 0), Vector3d(2, 2, 1), p);
    };
    m.near_defect = [](const Vector3d& p) {
      return segment_distance(Vector3d(1, 1, 0), Vector3d(1, 1, 1), p) < 0.01;
    };
    m.lo = Vector3d(-0.5, -0.5, -0.5);
    m.hi = Vector3d(2.5, 2.5, 1.5);
    out.push_back(m);
  }
  {
    TriangleMesh mesh = box_mesh(Vector3d::Zero(), Vector3d::Ones());
    for (int t : top_triangles(mesh)) {
      const Eigen::Vector3i repeated = mesh.triangles[t];
      mesh.triangles.push_back(repeated);
    }
    out.push_back(unit_box_case("a duplicated face", mesh));
  }
  // Standing upright (in the plane x = y), hung on the corner (1, 1, 1) only.
  out.push_back(box_with_fin("a dangling triangle", Vector3d(1, 1, 1), Vector3d(1.5, 1.5, 1),
                             Vector3d(1.3, 1.3, 1.6)));
  // On the box's top edge y = z = 1, rising steeply outward: three faces on that edge.
  out.push_back(box_with_fin("a fan of three faces on an edge", Vector3d(0, 1, 1),
                             Vector3d(1, 1, 1), Vector3d(0.5, 1.3, 2.0)));
  return out;
}

inline std::vector<SloppyMesh> damaged_meshes() {
  using Eigen::Vector3d;
  std::vector<SloppyMesh> out;
  {
    // 4 m x 4 m of gentle slope in 0.4 m cells with two holes of 0.8 m.
    SloppyMesh m;
    m.name = "a terrain sheet with holes";
    const int n = 10;
    auto height = [](double x, double y) { return 0.1 * std::sin(x) + 0.05 * y; };
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j)
        m.mesh.vertices.emplace_back(0.4 * i, 0.4 * j, height(0.4 * i, 0.4 * j));
    auto in_hole = [](int i, int j) {
      return ((i == 2 || i == 3) && (j == 2 || j == 3)) ||
             ((i == 6 || i == 7) && (j == 5 || j == 6));
    };
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        if (in_hole(i, j)) continue;
        const int a = i * (n + 1) + j, b = (i + 1) * (n + 1) + j;
        m.mesh.triangles.emplace_back(a, b, b + 1);
        m.mesh.triangles.emplace_back(a, b + 1, a + 1);
      }
    m.mesh.source = m.name;
    m.surface = m.mesh;
    // Below the triangulated sheet, not the smooth function it samples (the two part by up
    // to 2 mm mid-cell, where sin is concave).
    auto sheet_height = [height, n](double x, double y) {
      const int i = std::clamp(static_cast<int>(x / 0.4), 0, n - 1);
      const int j = std::clamp(static_cast<int>(y / 0.4), 0, n - 1);
      const double u = x / 0.4 - i, v = y / 0.4 - j;
      const double h00 = height(0.4 * i, 0.4 * j), h10 = height(0.4 * (i + 1), 0.4 * j);
      const double h01 = height(0.4 * i, 0.4 * (j + 1));
      const double h11 = height(0.4 * (i + 1), 0.4 * (j + 1));
      // Cells are cut along (i, j)-(i + 1, j + 1), as the triangles below are.
      return u >= v ? h00 + u * (h10 - h00) + v * (h11 - h10)
                    : h00 + v * (h01 - h00) + u * (h11 - h01);
    };
    m.inside = [sheet_height](const Vector3d& p) {
      return p.x() > 0 && p.x() < 4 && p.y() > 0 && p.y() < 4 &&
             p.z() < sheet_height(p.x(), p.y());
    };
    m.near_defect = [height](const Vector3d& p) {  // within 0.3 m of a hole
      const double dz = std::abs(p.z() - height(p.x(), p.y()));
      const double hole1 = std::max(std::abs(p.x() - 1.2), std::abs(p.y() - 1.2)) - 0.4;
      const double hole2 = std::max(std::abs(p.x() - 2.8), std::abs(p.y() - 2.4)) - 0.4;
      return std::min(hole1, hole2) < 0.3 && dz < 0.3;
    };
    m.lo = Vector3d(-1, -1, -1.5);
    m.hi = Vector3d(5, 5, 1.5);
    m.open = true;
    out.push_back(m);
  }
  {
    TriangleMesh mesh = box_mesh(Vector3d::Zero(), Vector3d::Ones());
    mesh.triangles.erase(mesh.triangles.begin() + top_triangles(mesh)[0]);
    SloppyMesh m = unit_box_case("a closed mesh with one face missing", mesh);
    m.surface = m.mesh;
    // The solid is cut near the missing triangle's plane, within the hole's size of it.
    m.near_defect = [](const Vector3d& p) { return (p - Vector3d(0.5, 0.5, 1.0)).norm() < 0.75; };
    m.open = true;
    out.push_back(m);
  }
  {
    // Every face twice, the copies with vertices of their own.
    const TriangleMesh box = box_mesh(Vector3d::Zero(), Vector3d::Ones());
    TriangleMesh mesh = box;
    for (const Eigen::Vector3i& t : box.triangles)
      append_triangle(mesh, box.vertices[t[0]], box.vertices[t[1]], box.vertices[t[2]]);
    out.push_back(unit_box_case("duplicated triangles", mesh));
  }
  {
    SloppyMesh m;
    m.name = "one component with flipped faces";
    m.mesh = box_mesh(Vector3d(0, 0, 0), Vector3d(1, 1, 1));
    const std::size_t first_flipped = m.mesh.triangles.size();
    append_box(m.mesh, Vector3d(1.5, 0, 0), Vector3d(2.5, 1, 0.6));
    for (std::size_t t = first_flipped; t < m.mesh.triangles.size(); ++t)
      std::swap(m.mesh.triangles[t][1], m.mesh.triangles[t][2]);
    m.mesh.source = m.name;
    m.surface = m.mesh;
    m.inside = [](const Vector3d& p) {
      return in_box(Vector3d(0, 0, 0), Vector3d(1, 1, 1), p) ||
             in_box(Vector3d(1.5, 0, 0), Vector3d(2.5, 1, 0.6), p);
    };
    m.near_defect = [](const Vector3d&) { return false; };
    m.lo = Vector3d(-0.5, -0.5, -0.5);
    m.hi = Vector3d(3.0, 1.5, 1.5);
    out.push_back(m);
  }
  return out;
}

}  // namespace motionopt::testing
