// Small closed meshes with known geometry for the backend tests (our own; independent of
// the procedural terrain generators they are checked against).
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "geometry/triangle_mesh.h"

namespace motionopt::testing {

// Volume enclosed by a closed mesh; positive when its triangles face outward.
inline double signed_volume(const TriangleMesh& m) {
  double v = 0.0;
  for (const Eigen::Vector3i& t : m.triangles)
    v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6.0;
  return v;
}

// Adds quad (a, b, c, d) as two triangles, flipped if needed so their normal is `outward`.
inline void add_quad(TriangleMesh& m, int a, int b, int c, int d, const Eigen::Vector3d& outward) {
  const Eigen::Vector3d n = (m.vertices[b] - m.vertices[a]).cross(m.vertices[c] - m.vertices[a]);
  if (n.dot(outward) >= 0.0) {
    m.triangles.emplace_back(a, b, c);
    m.triangles.emplace_back(a, c, d);
  } else {
    m.triangles.emplace_back(a, c, b);
    m.triangles.emplace_back(a, d, c);
  }
}

// Appends an axis-aligned box; vertex i of the box is (i&1 ? hi.x : lo.x, i&2 ?..., i&4 ...).
inline void append_box(TriangleMesh& m, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const int base = static_cast<int>(m.vertices.size());
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(),
                            i & 4 ? hi.z() : lo.z());
  auto v = [&](int i) { return base + i; };
  add_quad(m, v(0), v(2), v(6), v(4), -Eigen::Vector3d::UnitX());
  add_quad(m, v(1), v(3), v(7), v(5), Eigen::Vector3d::UnitX());
  add_quad(m, v(0), v(1), v(5), v(4), -Eigen::Vector3d::UnitY());
  add_quad(m, v(2), v(3), v(7), v(6), Eigen::Vector3d::UnitY());
  add_quad(m, v(0), v(1), v(3), v(2), -Eigen::Vector3d::UnitZ());
  add_quad(m, v(4), v(5), v(7), v(6), Eigen::Vector3d::UnitZ());
}

inline TriangleMesh box_mesh(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  TriangleMesh m;
  m.source = "test box";
  append_box(m, lo, hi);
  return m;
}

// Exact signed distance of an axis-aligned box and its gradient.
inline double box_sdf(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                      const Eigen::Vector3d& p, Eigen::Vector3d* gradient = nullptr) {
  const Eigen::Vector3d c = 0.5 * (lo + hi), h = 0.5 * (hi - lo);
  const Eigen::Vector3d d = p - c;
  const Eigen::Vector3d q = d.cwiseAbs() - h;
  const Eigen::Vector3d outside = q.cwiseMax(0.0);
  const double out_len = outside.norm();
  if (out_len > 0.0) {
    if (gradient) *gradient = (outside.array() * d.array().sign()).matrix() / out_len;
    return out_len;
  }
  int axis;
  const double depth = q.maxCoeff(&axis);
  if (gradient) {
    gradient->setZero();
    (*gradient)[axis] = d[axis] >= 0.0 ? 1.0 : -1.0;
  }
  return depth;
}

// Two boxes [0,1]x[0,1]x[0,1] and [1,2]x[1,2]x[0,1] touching along the vertical edge
// x = y = 1, welded there: that edge belongs to four triangles (not manifold).
inline TriangleMesh edge_touching_boxes_mesh() {
  TriangleMesh m;
  m.source = "test boxes touching along an edge";
  append_box(m, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1));
  append_box(m, Eigen::Vector3d(1, 1, 0), Eigen::Vector3d(2, 2, 1));
  // Weld box 2's vertices 0 (1,1,0) and 4 (1,1,1) onto box 1's vertices 3 and 7.
  for (Eigen::Vector3i& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      if (t[k] == 8) t[k] = 3;
      if (t[k] == 12) t[k] = 7;
    }
  return m;
}

// An L-shaped prism: profile (x, z) = (0,0) (2,0) (2,1) (1,1) (1,2) (0,2) extruded along
// y in [0, 1], shifted by `offset`. It has a concave edge along (1, y, 1).
inline TriangleMesh l_prism_mesh(const Eigen::Vector3d& offset = Eigen::Vector3d::Zero()) {
  TriangleMesh m;
  m.source = "test L prism";
  const double profile[6][2] = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  for (int y = 0; y < 2; ++y)
    for (const auto& xz : profile) m.vertices.push_back(offset + Eigen::Vector3d(xz[0], y, xz[1]));
  // Caps (y = 0 faces -y, y = 1 faces +y): a fan from vertex 0 sees the whole L.
  for (int k = 1; k < 5; ++k) {
    // (x, z) counter-clockwise seen from +y is clockwise seen from -y.
    const Eigen::Vector3i front(0, k, k + 1);
    const Eigen::Vector3d n = (m.vertices[front[1]] - m.vertices[front[0]])
                                  .cross(m.vertices[front[2]] - m.vertices[front[0]]);
    if (n.y() < 0.0)
      m.triangles.push_back(front);
    else
      m.triangles.emplace_back(0, k + 1, k);
    if (n.y() < 0.0)
      m.triangles.emplace_back(6, 6 + k + 1, 6 + k);
    else
      m.triangles.emplace_back(6, 6 + k, 6 + k + 1);
  }
  // Walls: outward normal of profile edge (a -> b) for a counter-clockwise (x, z) profile.
  for (int a = 0; a < 6; ++a) {
    const int b = (a + 1) % 6;
    const Eigen::Vector3d e = m.vertices[b] - m.vertices[a];
    const Eigen::Vector3d outward(e.z(), 0.0, -e.x());
    add_quad(m, a, b, 6 + b, 6 + a, outward);
  }
  return m;
}

// Icosphere of `subdivisions` levels (20 * 4^s triangles), centred at `centre`.
inline TriangleMesh icosphere_mesh(const Eigen::Vector3d& centre, double radius, int subdivisions) {
  TriangleMesh m;
  m.source = "test icosphere";
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  const double raw[12][3] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                             {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                             {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<Eigen::Vector3d> unit;
  for (const auto& r : raw) unit.push_back(Eigen::Vector3d(r[0], r[1], r[2]).normalized());
  std::vector<Eigen::Vector3i> tris = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) {
    std::vector<Eigen::Vector3i> next;
    std::vector<std::pair<std::pair<int, int>, int>> mids;
    auto midpoint = [&](int a, int b) {
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      for (const auto& [k, v] : mids)
        if (k == key) return v;
      unit.push_back((unit[a] + unit[b]).normalized());
      mids.emplace_back(key, static_cast<int>(unit.size()) - 1);
      return static_cast<int>(unit.size()) - 1;
    };
    for (const Eigen::Vector3i& f : tris) {
      const int ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
      next.emplace_back(f[0], ab, ca);
      next.emplace_back(f[1], bc, ab);
      next.emplace_back(f[2], ca, bc);
      next.emplace_back(ab, bc, ca);
    }
    tris = std::move(next);
  }
  for (const Eigen::Vector3d& u : unit) m.vertices.push_back(centre + radius * u);
  m.triangles = tris;
  if (signed_volume(m) < 0.0)
    for (Eigen::Vector3i& f : m.triangles) std::swap(f[1], f[2]);
  return m;
}

// Uniform points in [lo, hi], deterministic for the seed.
inline std::vector<Eigen::Vector3d> random_points(const Eigen::Vector3d& lo,
                                                  const Eigen::Vector3d& hi, int count,
                                                  std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < count; ++i) {
    Eigen::Vector3d p;
    for (int k = 0; k < 3; ++k)
      p[k] = lo[k] + (hi[k] - lo[k]) * (static_cast<double>(rng() >> 11) * 0x1.0p-53);
    out.push_back(p);
  }
  return out;
}

}  // namespace motionopt::testing
