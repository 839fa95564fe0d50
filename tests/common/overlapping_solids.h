// A level of overlapping closed solids, the way level designers and robotics scenes build
// terrain: a floor slab, rotated boxes and upright prisms ("cylinders") piled through each
// other and the floor, and two flights of stairs whose steps touch face to face, as one mesh
// of separate closed components. It knows each solid exactly, so tests and benchmarks can
// compare any backend with the exact union: outside, the distance is the minimum of the
// solids' own distances; the sign is exact everywhere. Deterministic for the seed.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "geometry/triangle_mesh.h"

namespace motionopt::testing {

struct SceneSolid {
  bool prism = false;  // false: box with half extents `half`
  int sides = 0;       // prism: regular polygon of circumradius half.x, height 2 half.z
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // local to world
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d half = Eigen::Vector3d::Ones();
};

// Squared distance from p to triangle abc (Ericson, Real-Time Collision Detection 5.1.5).
inline double point_triangle_squared_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                              const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.squaredNorm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.squaredNorm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).squaredNorm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.squaredNorm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).squaredNorm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).squaredNorm();
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).squaredNorm();
}

// Corners of a solid in its local frame: boxes 8, prisms 2 * sides (bottom ring, top ring).
inline std::vector<Eigen::Vector3d> solid_local_corners(const SceneSolid& s) {
  std::vector<Eigen::Vector3d> out;
  if (!s.prism) {
    for (int i = 0; i < 8; ++i)
      out.emplace_back(i & 1 ? s.half.x() : -s.half.x(), i & 2 ? s.half.y() : -s.half.y(),
                       i & 4 ? s.half.z() : -s.half.z());
    return out;
  }
  for (int ring = 0; ring < 2; ++ring)
    for (int k = 0; k < s.sides; ++k) {
      const double a = 2.0 * M_PI * k / s.sides;
      out.emplace_back(s.half.x() * std::cos(a), s.half.x() * std::sin(a),
                       ring ? s.half.z() : -s.half.z());
    }
  return out;
}

// The solid's closed, outward-oriented triangles, appended to `mesh` as a component of its own.
inline void append_solid(TriangleMesh& mesh, const SceneSolid& s) {
  const int base = static_cast<int>(mesh.vertices.size());
  for (const Eigen::Vector3d& c : solid_local_corners(s))
    mesh.vertices.push_back(s.center + s.rotation * c);
  auto quad = [&](int a, int b, int c, int d) {  // CCW seen from outside
    mesh.triangles.emplace_back(base + a, base + b, base + c);
    mesh.triangles.emplace_back(base + a, base + c, base + d);
  };
  if (!s.prism) {
    quad(0, 2, 3, 1), quad(4, 5, 7, 6), quad(0, 1, 5, 4);
    quad(2, 6, 7, 3), quad(0, 4, 6, 2), quad(1, 3, 7, 5);
    return;
  }
  const int n = s.sides;
  for (int k = 0; k < n; ++k) quad(k, (k + 1) % n, n + (k + 1) % n, n + k);
  for (int k = 1; k + 1 < n; ++k) {
    mesh.triangles.emplace_back(base, base + k + 1, base + k);              // bottom, facing down
    mesh.triangles.emplace_back(base + n, base + n + k, base + n + k + 1);  // top, facing up
  }
}

// Exact signed distance of one solid (convex: inside, minus the nearest face plane's
// distance; outside, the distance to its faces).
inline double solid_signed_distance(const SceneSolid& s, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = s.rotation.transpose() * (p - s.center);
  if (!s.prism) {
    const Eigen::Vector3d d = q.cwiseAbs() - s.half;
    const double outside = d.cwiseMax(0.0).norm();
    return outside > 0.0 ? outside : d.maxCoeff();
  }
  double plane = std::abs(q.z()) - s.half.z();
  const double apothem = s.half.x() * std::cos(M_PI / s.sides);
  for (int k = 0; k < s.sides; ++k) {
    const double a = 2.0 * M_PI * (k + 0.5) / s.sides;
    plane = std::max(plane, q.x() * std::cos(a) + q.y() * std::sin(a) - apothem);
  }
  if (plane <= 0.0) return plane;
  TriangleMesh own;
  SceneSolid local = s;
  local.rotation.setIdentity();
  local.center.setZero();
  append_solid(own, local);
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3i& t : own.triangles)
    best = std::min(best, point_triangle_squared_distance(q, own.vertices[t[0]], own.vertices[t[1]],
                                                          own.vertices[t[2]]));
  return std::sqrt(best);
}

struct OverlappingSolidsScene {
  std::vector<SceneSolid> solids;
  TriangleMesh mesh;
  Eigen::Vector3d lo, hi;  // bounds of the solids

  // Exact outside (min over the solids); inside, the sign is exact and the value is the
  // deepest single solid's depth (never deeper than the union's true depth).
  double signed_distance(const Eigen::Vector3d& p) const {
    double best = std::numeric_limits<double>::infinity();
    for (const SceneSolid& s : solids) best = std::min(best, solid_signed_distance(s, p));
    return best;
  }
};

// `size` x `size` metres: a floor slab 0.5 m thick (top at z = 0); `count` rotated boxes and
// 16-sided prisms (every fourth), piled through it and each other on the half x < -1; two
// facing flights of 8 steps on the other half (separate boxes touching face to face, the
// flights overlapping where they meet).
inline OverlappingSolidsScene overlapping_solids_scene(double size = 12.0, int count = 100,
                                                       std::uint64_t seed = 7) {
  OverlappingSolidsScene scene;
  std::mt19937_64 rng(seed);
  auto uniform = [&](double a, double b) {
    return a + (b - a) * (static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0));
  };
  const double h = 0.5 * size;
  SceneSolid floor;
  floor.center = Eigen::Vector3d(0, 0, -0.25);
  floor.half = Eigen::Vector3d(h, h, 0.25);
  scene.solids.push_back(floor);
  for (int i = 0; i < count; ++i) {
    SceneSolid s;
    s.prism = i % 4 == 3;
    s.sides = s.prism ? 16 : 0;
    const Eigen::Vector3d axis =
        Eigen::Vector3d(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)).normalized();
    s.rotation = Eigen::AngleAxisd(uniform(0, M_PI), axis).toRotationMatrix();
    s.half = Eigen::Vector3d(uniform(0.15, 0.6), uniform(0.15, 0.6), uniform(0.15, 0.6));
    s.center =
        Eigen::Vector3d(uniform(-h + 0.8, -1.0), uniform(-h + 0.8, h - 0.8), uniform(-0.3, 0.9));
    scene.solids.push_back(s);
  }
  for (int flight = 0; flight < 2; ++flight)
    for (int step = 0; step < 8; ++step) {
      SceneSolid s;
      const double rise = 0.15 * (step + 1), x = 0.3 * step + 0.15;
      s.half = Eigen::Vector3d(0.15, 0.6, 0.5 * rise);
      s.center = Eigen::Vector3d(flight ? h - 1.0 - x : 1.0 + x, 0.5 * h, 0.5 * rise);
      scene.solids.push_back(s);
    }
  scene.mesh.source = "overlapping solids scene";
  for (const SceneSolid& s : scene.solids) append_solid(scene.mesh, s);
  scene.lo = scene.hi = scene.mesh.vertices[0];
  for (const Eigen::Vector3d& v : scene.mesh.vertices)
    scene.lo = scene.lo.cwiseMin(v), scene.hi = scene.hi.cwiseMax(v);
  return scene;
}

}  // namespace motionopt::testing
