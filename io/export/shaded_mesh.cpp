#include "io/export/shaded_mesh.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

#include "geometry/mesh_io.h"

namespace motionopt {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A surface of revolution about z from a profile (r, z, normal_r, normal_z), bottom to top;
// rings of `segments` vertices; profile points with r == 0 are poles.
ShadedMesh revolve(const std::vector<Eigen::Vector4d>& profile, int segments) {
  ShadedMesh mesh;
  const int rings = static_cast<int>(profile.size());
  for (const Eigen::Vector4d& p : profile) {
    for (int s = 0; s < segments; ++s) {
      const double phi = 2.0 * kPi * s / segments;
      const double c = std::cos(phi), sn = std::sin(phi);
      mesh.vertices.emplace_back(p[0] * c, p[0] * sn, p[1]);
      mesh.normals.push_back(Eigen::Vector3d(p[2] * c, p[2] * sn, p[3]).normalized());
    }
  }
  for (int r = 0; r + 1 < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const int a = r * segments + s, b = r * segments + (s + 1) % segments;
      const int c = a + segments, d = b + segments;
      if (profile[r][0] > 0.0) mesh.triangles.emplace_back(a, b, d);
      if (profile[r + 1][0] > 0.0) mesh.triangles.emplace_back(a, d, c);
    }
  }
  return mesh;
}

void require_segments(int segments) {
  if (segments < 3) {
    throw std::invalid_argument("shaded_mesh: segments must be >= 3, got " +
                                std::to_string(segments));
  }
}

// A disc at height z facing +z (up) or -z.
ShadedMesh disc(double radius, double z, bool up, int segments) {
  ShadedMesh mesh;
  const Eigen::Vector3d n(0, 0, up ? 1.0 : -1.0);
  mesh.vertices.emplace_back(0, 0, z);
  mesh.normals.push_back(n);
  for (int s = 0; s < segments; ++s) {
    const double phi = 2.0 * kPi * s / segments;
    mesh.vertices.emplace_back(radius * std::cos(phi), radius * std::sin(phi), z);
    mesh.normals.push_back(n);
  }
  for (int s = 0; s < segments; ++s) {
    const int a = 1 + s, b = 1 + (s + 1) % segments;
    if (up) {
      mesh.triangles.emplace_back(0, a, b);
    } else {
      mesh.triangles.emplace_back(0, b, a);
    }
  }
  return mesh;
}

ShadedMesh transformed(ShadedMesh mesh, const Eigen::Vector3d& pos, const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d r = q.normalized().toRotationMatrix();
  for (Eigen::Vector3d& v : mesh.vertices) v = r * v + pos;
  for (Eigen::Vector3d& n : mesh.normals) n = r * n;
  return mesh;
}

}  // namespace

void ShadedMesh::append(const ShadedMesh& other) {
  const int offset = static_cast<int>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  normals.insert(normals.end(), other.normals.begin(), other.normals.end());
  for (const Eigen::Vector3i& t : other.triangles) {
    triangles.push_back(t + Eigen::Vector3i::Constant(offset));
  }
}

ShadedMesh sphere_mesh(double radius, int segments) {
  return capsule_mesh(radius, 0.0, segments);
}

ShadedMesh capsule_mesh(double radius, double half_length, int segments) {
  require_segments(segments);
  const int half_rings = std::max(2, segments / 4);
  std::vector<Eigen::Vector4d> profile;
  // Bottom hemisphere (pole first), then top hemisphere; the two equators are separate
  // rings so the cylindrical part has straight sides.
  for (int i = 0; i <= half_rings; ++i) {
    const double theta = -0.5 * kPi + 0.5 * kPi * i / half_rings;
    const double c = std::cos(theta), s = std::sin(theta);
    profile.emplace_back(radius * c, -half_length + radius * s, c, s);
  }
  for (int i = half_length > 0.0 ? 0 : 1; i <= half_rings; ++i) {  // a sphere has one equator
    const double theta = 0.5 * kPi * i / half_rings;
    const double c = std::cos(theta), s = std::sin(theta);
    profile.emplace_back(radius * c, half_length + radius * s, c, s);
  }
  for (Eigen::Vector4d& p : profile) {
    if (std::abs(p[0]) < 1e-12 * std::max(radius, 1.0)) p[0] = 0.0;  // exact poles
  }
  return revolve(profile, segments);
}

ShadedMesh cylinder_mesh(double radius, double half_length, int segments) {
  require_segments(segments);
  ShadedMesh mesh = revolve({Eigen::Vector4d(radius, -half_length, 1, 0),
                             Eigen::Vector4d(radius, half_length, 1, 0)},
                            segments);
  mesh.append(disc(radius, half_length, true, segments));
  mesh.append(disc(radius, -half_length, false, segments));
  return mesh;
}

ShadedMesh box_mesh(const Eigen::Vector3d& h) {
  ShadedMesh mesh;
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign = -1; sign <= 1; sign += 2) {
      // Face normal n along `axis`; u, v span the face with u x v = n.
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      n[axis] = sign;
      Eigen::Vector3d u = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
      u[(axis + 1) % 3] = 1.0;
      v[(axis + 2) % 3] = 1.0;
      if (sign < 0) std::swap(u, v);
      const int base = static_cast<int>(mesh.vertices.size());
      const Eigen::Vector3d centre = n.cwiseProduct(h);
      const Eigen::Vector3d du = u.cwiseProduct(h), dv = v.cwiseProduct(h);
      for (const auto& [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
        mesh.vertices.push_back(centre + a * du + b * dv);
        mesh.normals.push_back(n);
      }
      mesh.triangles.emplace_back(base, base + 1, base + 2);
      mesh.triangles.emplace_back(base, base + 2, base + 3);
    }
  }
  return mesh;
}

ShadedMesh flat_shaded(const TriangleMesh& source) {
  ShadedMesh mesh;
  mesh.vertices.reserve(source.triangles.size() * 3);
  mesh.normals.reserve(source.triangles.size() * 3);
  mesh.triangles.reserve(source.triangles.size());
  for (const Eigen::Vector3i& t : source.triangles) {
    const Eigen::Vector3d& a = source.vertices.at(t[0]);
    const Eigen::Vector3d& b = source.vertices.at(t[1]);
    const Eigen::Vector3d& c = source.vertices.at(t[2]);
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const double length = n.norm();
    if (!(length > 0.0)) continue;
    const int base = static_cast<int>(mesh.vertices.size());
    for (const Eigen::Vector3d* p : {&a, &b, &c}) {
      mesh.vertices.push_back(*p);
      mesh.normals.push_back(n / length);
    }
    mesh.triangles.emplace_back(base, base + 1, base + 2);
  }
  return mesh;
}

ShadedMesh geom_mesh(const Geom& geom, int segments) {
  ShadedMesh local;
  switch (geom.type) {
    case GeomType::kSphere:
      local = sphere_mesh(geom.size[0], segments);
      break;
    case GeomType::kBox:
      local = box_mesh(geom.size);
      break;
    case GeomType::kCapsule:
      local = capsule_mesh(geom.size[0], geom.size[1], segments);
      break;
    case GeomType::kCylinder:
      local = cylinder_mesh(geom.size[0], geom.size[1], segments);
      break;
    case GeomType::kMesh: {
      TriangleMesh file;
      try {
        file = load_mesh(geom.mesh_file);
      } catch (const std::exception& e) {
        throw std::runtime_error("geom '" + geom.name + "': " + e.what());
      }
      for (Eigen::Vector3d& v : file.vertices) v = v.cwiseProduct(geom.mesh_scale);
      local = flat_shaded(file);
      break;
    }
  }
  return transformed(std::move(local), geom.pos, geom.quat);
}

ShadedMesh body_mesh(const Body& body, int segments) {
  ShadedMesh mesh;
  for (const Geom& geom : body.geoms) mesh.append(geom_mesh(geom, segments));
  return mesh;
}

}  // namespace motionopt
