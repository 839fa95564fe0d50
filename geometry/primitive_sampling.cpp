#include "geometry/primitive_sampling.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

namespace motionopt {
namespace {

constexpr double kPi = 3.14159265358979323846;

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("primitive sampling: " + what);
}

// torch.linspace(0, 1, n) * 2h - h: n points from -h to h; a single point sits at -h.
double linspace_point(int k, int n, double h) {
  const double t = n > 1 ? static_cast<double>(k) / (n - 1) : 0.0;
  return t * 2.0 * h - h;
}

// Unit icosphere in trimesh's vertex order.
std::vector<Eigen::Vector3d> unit_icosphere(int subdivisions) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                    {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                    {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p.normalize();
  // The icosahedron's faces: triples of mutually adjacent vertices (edge length 2 before
  // normalizing); orientation does not matter for the vertex order.
  std::vector<Eigen::Vector3i> faces;
  const double edge2 = (v[0] - v[1]).squaredNorm();
  auto adjacent = [&](int a, int b) {
    return std::abs((v[a] - v[b]).squaredNorm() - edge2) < 1e-9;
  };
  for (int a = 0; a < 12; ++a) {
    for (int b = a + 1; b < 12; ++b) {
      for (int c = b + 1; c < 12; ++c) {
        if (adjacent(a, b) && adjacent(b, c) && adjacent(a, c)) faces.emplace_back(a, b, c);
      }
    }
  }
  for (int level = 0; level < subdivisions; ++level) {
    // Unique edges as (larger, smaller), sorted: trimesh's unique_rows order.
    std::vector<std::pair<int, int>> edges;
    for (const auto& f : faces) {
      for (int k = 0; k < 3; ++k) {
        const int a = f[k], b = f[(k + 1) % 3];
        edges.emplace_back(std::max(a, b), std::min(a, b));
      }
    }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    const int base = static_cast<int>(v.size());
    auto midpoint = [&](int a, int b) {
      const std::pair<int, int> key(std::max(a, b), std::min(a, b));
      return base +
             static_cast<int>(std::lower_bound(edges.begin(), edges.end(), key) - edges.begin());
    };
    for (const auto& e : edges) v.push_back(0.5 * (v[e.first] + v[e.second]));
    std::vector<Eigen::Vector3i> finer;
    for (const auto& f : faces) {
      const int ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
      finer.emplace_back(f[0], ab, ca);
      finer.emplace_back(ab, f[1], bc);
      finer.emplace_back(ca, bc, f[2]);
      finer.emplace_back(ab, bc, ca);
    }
    faces = std::move(finer);
    for (auto& p : v) p.normalize();
  }
  return v;
}

// Rings of the capsule/cylinder layout: circle position major, slice minor.
void append_rings(double radius, double half_length, int circle_points, int slices,
                  std::vector<Eigen::Vector3d>& out) {
  for (int c = 0; c < circle_points; ++c) {
    const double theta = 2.0 * kPi * c / circle_points;
    for (int s = 0; s < slices; ++s) {
      out.emplace_back(radius * std::cos(theta), radius * std::sin(theta),
                       linspace_point(s, slices, half_length));
    }
  }
}

}  // namespace

std::vector<Eigen::Vector3d> sample_sphere(double radius, const PointSamplingOptions& o) {
  require(radius > 0.0, "sphere radius must be positive, got " + std::to_string(radius));
  require(o.sphere_num_subdivisions >= 0 && o.sphere_num_subdivisions <= 8,
          "sphere_num_subdivisions must be in [0, 8]");
  std::vector<Eigen::Vector3d> points = unit_icosphere(o.sphere_num_subdivisions);
  for (auto& p : points) p *= radius;
  return points;
}

std::vector<Eigen::Vector3d> sample_box(const Eigen::Vector3d& half_sizes,
                                        const PointSamplingOptions& o) {
  require((half_sizes.array() > 0.0).all(), "box half sizes must be positive");
  require(o.box_num_slices > 0 && o.box_dim_x > 0 && o.box_dim_y > 0,
          "box_num_slices, box_dim_x and box_dim_y must be positive");
  std::vector<Eigen::Vector3d> points;
  for (int s = 0; s < o.box_num_slices; ++s) {
    const double z = linspace_point(s, o.box_num_slices, half_sizes.z());
    for (int i = 0; i < o.box_dim_x; ++i) {
      for (int j = 0; j < o.box_dim_y; ++j) {
        points.emplace_back(linspace_point(i, o.box_dim_x, half_sizes.x()),
                            linspace_point(j, o.box_dim_y, half_sizes.y()), z);
      }
    }
  }
  return points;
}

std::vector<Eigen::Vector3d> sample_capsule(double radius, double half_length,
                                            const PointSamplingOptions& o) {
  require(radius > 0.0 && half_length >= 0.0, "capsule needs radius > 0 and half_length >= 0");
  require(o.capsule_num_circle_points > 0 && o.capsule_num_cylinder_slices > 0,
          "capsule_num_circle_points and capsule_num_cylinder_slices must be positive");
  std::vector<Eigen::Vector3d> points;
  if (o.capsule_hemispheres) {
    PointSamplingOptions sphere = o;
    sphere.sphere_num_subdivisions = o.capsule_num_sphere_subdivisions;
    const std::vector<Eigen::Vector3d> ball = sample_sphere(radius, sphere);
    for (const auto& p : ball) {
      if (p.z() > 1e-5) points.push_back(p + Eigen::Vector3d(0, 0, half_length));
    }
    for (const auto& p : ball) {
      if (p.z() < -1e-5) points.push_back(p - Eigen::Vector3d(0, 0, half_length));
    }
  }
  append_rings(radius, half_length, o.capsule_num_circle_points, o.capsule_num_cylinder_slices,
               points);
  return points;
}

std::vector<Eigen::Vector3d> sample_cylinder(double radius, double half_length,
                                             const PointSamplingOptions& o) {
  require(radius > 0.0 && half_length >= 0.0, "cylinder needs radius > 0 and half_length >= 0");
  require(o.cylinder_num_circle_points > 0 && o.cylinder_num_slices > 0,
          "cylinder_num_circle_points and cylinder_num_slices must be positive");
  std::vector<Eigen::Vector3d> points;
  append_rings(radius, half_length, o.cylinder_num_circle_points, o.cylinder_num_slices, points);
  points.emplace_back(0.0, 0.0, -half_length);
  points.emplace_back(0.0, 0.0, half_length);
  return points;
}

int mesh_sample_count(const TriangleMesh& mesh, const PointSamplingOptions& o) {
  if (!(o.mesh_points_per_m2 > 0.0)) return o.mesh_num_points;
  double area = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    if (t.minCoeff() < 0 || static_cast<size_t>(t.maxCoeff()) >= mesh.vertices.size()) continue;
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    area += 0.5 * (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a).norm();
  }
  const double count = std::max(1.0, std::round(area * o.mesh_points_per_m2));
  require(count <= 1e7, (mesh.source.empty() ? std::string("mesh") : mesh.source) +
                            ": mesh_points_per_m2 x area asks for " + std::to_string(count) +
                            " points (over 10 million)");
  return static_cast<int>(count);
}

std::vector<Eigen::Vector3d> sample_mesh_surface(const TriangleMesh& mesh, int count,
                                                 std::uint64_t seed) {
  require(count >= 0, "mesh sample count must be >= 0");
  const std::string name = mesh.source.empty() ? "mesh" : mesh.source;
  std::vector<double> cumulative;
  cumulative.reserve(mesh.triangles.size());
  double total = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      require(t[k] >= 0 && static_cast<size_t>(t[k]) < mesh.vertices.size(),
              name + ": triangle index out of range");
    }
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    total += 0.5 * (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a).norm();
    cumulative.push_back(total);
  }
  require(total > 0.0 && std::isfinite(total), name + ": mesh has no surface area to sample");
  std::mt19937_64 rng(seed);
  auto uniform01 = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  std::vector<Eigen::Vector3d> points;
  points.reserve(count);
  for (int k = 0; k < count; ++k) {
    const double pick = uniform01() * total;
    const size_t f = std::min<size_t>(
        std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin(),
        cumulative.size() - 1);
    const Eigen::Vector3i& t = mesh.triangles[f];
    // Uniform on the triangle: sqrt warps the first coordinate.
    const double r1 = std::sqrt(uniform01()), r2 = uniform01();
    points.push_back((1.0 - r1) * mesh.vertices[t[0]] + r1 * (1.0 - r2) * mesh.vertices[t[1]] +
                     r1 * r2 * mesh.vertices[t[2]]);
  }
  return points;
}

}  // namespace motionopt
