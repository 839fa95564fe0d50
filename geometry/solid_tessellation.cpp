#include "geometry/solid_tessellation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace motionopt {
namespace {

using Eigen::Vector3d;
using Eigen::Vector3i;

constexpr double kPi = 3.14159265358979323846;
// Keeps a huge curved solid from asking for millions of triangles (its sag then grows).
constexpr int kMaxSegments = 2048;

// Angular step whose inscribed triangles stay within `sag` of a sphere of radius r: the
// widest cell, delta x delta at the equator, splits into right triangles of angular
// circumradius delta / sqrt(2), whose sag is r (1 - cos(delta / sqrt(2))) < r delta^2 / 4 =
// sag / 2.
double angular_step(double r, double sag) { return std::sqrt(2.0 * sag / std::max(r, 1e-9)); }

int segments(double angle, double step) {
  return std::clamp(static_cast<int>(std::ceil(angle / step)), 1, kMaxSegments);
}

// A profile (rho, z) from the bottom pole (rho = 0) to the top pole (rho = 0), revolved
// about z in n segments.
TriangleMesh revolve(const std::vector<Eigen::Vector2d>& profile, int n) {
  TriangleMesh m;
  const int rings = static_cast<int>(profile.size()) - 2;
  m.vertices.push_back(Vector3d(0.0, 0.0, profile.front()[1]));
  for (int k = 1; k <= rings; ++k)
    for (int j = 0; j < n; ++j) {
      const double theta = 2.0 * kPi * j / n;
      m.vertices.push_back(Vector3d(profile[k][0] * std::cos(theta),
                                    profile[k][0] * std::sin(theta), profile[k][1]));
    }
  m.vertices.push_back(Vector3d(0.0, 0.0, profile.back()[1]));
  const int top = static_cast<int>(m.vertices.size()) - 1;
  auto ring = [n](int k, int j) { return 1 + (k - 1) * n + (j % n); };
  for (int j = 0; j < n; ++j) {
    m.triangles.push_back(Vector3i(0, ring(1, j + 1), ring(1, j)));
    for (int k = 1; k < rings; ++k) {
      const int a = ring(k, j), b = ring(k, j + 1), c = ring(k + 1, j + 1), d = ring(k + 1, j);
      m.triangles.push_back(Vector3i(a, b, c));
      m.triangles.push_back(Vector3i(a, c, d));
    }
    m.triangles.push_back(Vector3i(top, ring(rings, j), ring(rings, j + 1)));
  }
  return m;
}

// Arc of radius r centred at (0, z0) from angle a0 to a1 (0 at the equator), steps + 1 points.
void append_arc(std::vector<Eigen::Vector2d>& profile, double r, double z0, double a0, double a1,
                int steps) {
  for (int i = 0; i <= steps; ++i) {
    const double a = a0 + (a1 - a0) * i / steps;
    profile.push_back({r * std::cos(a), z0 + r * std::sin(a)});
  }
}

// The poles lie on the axis exactly.
void close_poles(std::vector<Eigen::Vector2d>& profile) {
  profile.front()[0] = 0.0;
  profile.back()[0] = 0.0;
}

TriangleMesh box_mesh(const Vector3d& lo, const Vector3d& hi) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back(
        Vector3d(i & 1 ? hi[0] : lo[0], i & 2 ? hi[1] : lo[1], i & 4 ? hi[2] : lo[2]));
  static const int kFaces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6},
                                    {0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7},
                                    {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& f : kFaces) m.triangles.push_back(Vector3i(f[0], f[1], f[2]));
  return m;
}

TriangleMesh sphere_mesh(const Vector3d& radii, double sag) {
  const double step = angular_step(radii.maxCoeff(), sag);
  std::vector<Eigen::Vector2d> profile;
  append_arc(profile, 1.0, 0.0, -0.5 * kPi, 0.5 * kPi, std::max(2, segments(kPi, step)));
  close_poles(profile);
  TriangleMesh m = revolve(profile, std::max(3, segments(2.0 * kPi, step)));
  for (Vector3d& v : m.vertices) v = v.cwiseProduct(radii);
  return m;
}

TriangleMesh capsule_mesh(double r, double h, double sag) {
  const double step = angular_step(r, sag);
  const int quarter = std::max(1, segments(0.5 * kPi, step));
  std::vector<Eigen::Vector2d> profile;
  append_arc(profile, r, -h, -0.5 * kPi, 0.0, quarter);
  append_arc(profile, r, h, 0.0, 0.5 * kPi, quarter);
  close_poles(profile);
  return revolve(profile, std::max(3, segments(2.0 * kPi, step)));
}

TriangleMesh cylinder_mesh(double r, double h, double sag) {
  const std::vector<Eigen::Vector2d> profile = {{0.0, -h}, {r, -h}, {r, h}, {0.0, h}};
  return revolve(profile, std::max(3, segments(2.0 * kPi, angular_step(r, sag))));
}

TriangleMesh heightfield_mesh(const SolidHeightfield& hf, const Eigen::Vector4d& size) {
  TriangleMesh m;
  const int nr = hf.nrow, nc = hf.ncol;
  auto x_of = [&](int c) { return -size[0] + 2.0 * size[0] * c / (nc - 1); };
  auto y_of = [&](int r) { return -size[1] + 2.0 * size[1] * r / (nr - 1); };
  for (int r = 0; r < nr; ++r)
    for (int c = 0; c < nc; ++c)
      m.vertices.push_back(Vector3d(x_of(c), y_of(r), hf.at(r, c) * size[2]));
  auto top = [nc](int r, int c) { return r * nc + c; };
  for (int r = 0; r + 1 < nr; ++r)
    for (int c = 0; c + 1 < nc; ++c) {  // MuJoCo's diagonal: (r, c) to (r + 1, c + 1)
      m.triangles.push_back(Vector3i(top(r, c), top(r, c + 1), top(r + 1, c + 1)));
      m.triangles.push_back(Vector3i(top(r, c), top(r + 1, c + 1), top(r + 1, c)));
    }
  // The rim, counter-clockwise seen from above, with a wall down to the floor.
  std::vector<int> rim;
  for (int c = 0; c < nc - 1; ++c) rim.push_back(top(0, c));
  for (int r = 0; r < nr - 1; ++r) rim.push_back(top(r, nc - 1));
  for (int c = nc - 1; c > 0; --c) rim.push_back(top(nr - 1, c));
  for (int r = nr - 1; r > 0; --r) rim.push_back(top(r, 0));
  const int first_bottom = static_cast<int>(m.vertices.size());
  for (int v : rim) m.vertices.push_back(Vector3d(m.vertices[v][0], m.vertices[v][1], -size[3]));
  const int centre = static_cast<int>(m.vertices.size());
  m.vertices.push_back(Vector3d(0.0, 0.0, -size[3]));
  const int n = static_cast<int>(rim.size());
  for (int i = 0; i < n; ++i) {
    const int a = rim[i], b = rim[(i + 1) % n];
    const int a_low = first_bottom + i, b_low = first_bottom + (i + 1) % n;
    m.triangles.push_back(Vector3i(a, a_low, b_low));
    m.triangles.push_back(Vector3i(a, b_low, b));
    m.triangles.push_back(Vector3i(centre, b_low, a_low));
  }
  return m;
}

// The solid in its own frame; unbounded planes are built by the caller.
TriangleMesh local_mesh(const Solid& s, const TessellationOptions& o) {
  const Eigen::Vector4d& z = s.size;
  switch (s.type) {
    case SolidType::kPlane:
      return box_mesh(Vector3d(-z[0], -z[1], -kPlaneSolidDepth), Vector3d(z[0], z[1], 0.0));
    case SolidType::kBox:
      return box_mesh(-z.head<3>(), z.head<3>());
    case SolidType::kSphere:
      return sphere_mesh(Vector3d::Constant(z[0]), o.max_sag);
    case SolidType::kEllipsoid:
      return sphere_mesh(z.head<3>(), o.max_sag);
    case SolidType::kCapsule:
      return capsule_mesh(z[0], z[1], o.max_sag);
    case SolidType::kCylinder:
      return cylinder_mesh(z[0], z[1], o.max_sag);
    case SolidType::kMesh:
      if (!s.mesh) throw std::invalid_argument(s.name + ": mesh solid without a mesh");
      return *s.mesh;
    case SolidType::kHeightfield:
      if (!s.heightfield || s.heightfield->nrow < 2 || s.heightfield->ncol < 2)
        throw std::invalid_argument(s.name + ": hfield solid needs at least 2 x 2 samples");
      return heightfield_mesh(*s.heightfield, z);
  }
  throw std::logic_error("tessellate_solids: unknown solid type");
}

void append_posed(TriangleMesh& out, const TriangleMesh& local, const Solid& s) {
  const int offset = static_cast<int>(out.vertices.size());
  for (const Vector3d& v : local.vertices) out.vertices.push_back(s.to_world(v));
  for (const Vector3i& t : local.triangles) out.triangles.push_back(t.array() + offset);
}

bool unbounded_plane(const Solid& s) { return s.type == SolidType::kPlane && !s.bounded_plane(); }

}  // namespace

TriangleMesh tessellate_solids(const std::vector<Solid>& solids,
                               const TessellationOptions& options) {
  std::vector<TriangleMesh> posed(solids.size());
  std::vector<Vector3d> others;  // world vertices of every solid but the unbounded planes
  for (size_t i = 0; i < solids.size(); ++i) {
    if (unbounded_plane(solids[i])) continue;
    append_posed(posed[i], local_mesh(solids[i], options), solids[i]);
    others.insert(others.end(), posed[i].vertices.begin(), posed[i].vertices.end());
  }
  TriangleMesh out;
  out.source = "tessellated solids";
  for (size_t i = 0; i < solids.size(); ++i) {
    const Solid& s = solids[i];
    if (unbounded_plane(s)) {
      Eigen::Vector2d half = Eigen::Vector2d::Constant(options.plane_margin);
      for (const Vector3d& v : others)
        half = half.cwiseMax(s.to_local(v).head<2>().cwiseAbs() +
                             Eigen::Vector2d::Constant(options.plane_margin));
      append_posed(out,
                   box_mesh(Vector3d(-half[0], -half[1], -kPlaneSolidDepth),
                            Vector3d(half[0], half[1], 0.0)),
                   s);
    } else {
      const int offset = static_cast<int>(out.vertices.size());
      out.vertices.insert(out.vertices.end(), posed[i].vertices.begin(), posed[i].vertices.end());
      for (const Vector3i& t : posed[i].triangles) out.triangles.push_back(t.array() + offset);
    }
  }
  return out;
}

}  // namespace motionopt
