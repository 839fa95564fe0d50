#include "geometry/embree/embree_signed_distance.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

#include "geometry/embree/embree_mesh_query.h"

namespace motionopt {

struct EmbreeSignedDistance::Normals {
  std::vector<Eigen::Vector3d> face;    // unit, per triangle
  std::vector<Eigen::Vector3d> vertex;  // angle-weighted sum of face normals
  std::vector<Eigen::Vector3d> edge;    // sum of the two face normals (manifold edges)
  std::vector<int> triangle_edge;       // 3 per triangle: edge id of v0v1, v1v2, v2v0
  // Edges with more than two triangles: their triangles (sector rule).
  std::unordered_map<int, std::vector<int>> shared_edge_triangles;
};

namespace {

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

// The solid angle around an edge is cut by its triangles into sectors; the query lies in
// one, bounded by two triangles whose normals both point into (air) or out of (solid) it.
double sign_at_shared_edge(const TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& face,
                           const std::vector<int>& triangles, const Eigen::Vector3d& a,
                           const Eigen::Vector3d& b, const Eigen::Vector3d& w) {
  const Eigen::Vector3d e = (b - a).normalized();
  auto perpendicular = [&](const Eigen::Vector3d& v) { return v - v.dot(e) * e; };
  // In-plane direction from the edge towards each triangle's third vertex.
  std::vector<Eigen::Vector3d> u;
  for (int t : triangles) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    Eigen::Vector3d far_vertex = mesh.vertices[tri[0]];
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& v = mesh.vertices[tri[k]];
      if ((v - a).squaredNorm() > 0.0 && (v - b).squaredNorm() > 0.0) far_vertex = v;
    }
    u.push_back(perpendicular(far_vertex - a).normalized());
  }
  const Eigen::Vector3d ref = u[0];
  auto angle = [&](const Eigen::Vector3d& v) {
    double t = std::atan2(ref.cross(v).dot(e), ref.dot(v));
    return t < 0.0 ? t + 2.0 * M_PI : t;
  };
  const double tw = angle(perpendicular(w));
  int below = -1, above = -1;
  double below_angle = -1.0, above_angle = 1e9;
  for (size_t i = 0; i < u.size(); ++i) {
    const double t = i == 0 ? 0.0 : angle(u[i]);
    if (t <= tw && t > below_angle) below_angle = t, below = static_cast<int>(i);
    if (t > tw && t < above_angle) above_angle = t, above = static_cast<int>(i);
  }
  // Cyclic wrap: no triangle above -> the first one (smallest angle, ref at 0); none below
  // cannot happen since ref is at angle 0 <= tw.
  if (above < 0) above = 0;
  if (below < 0) below = 0;
  const Eigen::Vector3d n = face[triangles[below]] + face[triangles[above]];
  return w.dot(n) >= 0.0 ? 1.0 : -1.0;
}

}  // namespace

EmbreeSignedDistance::EmbreeSignedDistance(const TriangleMesh& mesh)
    : mesh_query_(std::make_unique<EmbreeMeshQuery>(mesh)), normals_(std::make_unique<Normals>()) {
  Normals& n = *normals_;
  const size_t nt = mesh.triangles.size();
  n.face.resize(nt);
  n.vertex.assign(mesh.vertices.size(), Eigen::Vector3d::Zero());
  n.triangle_edge.resize(3 * nt);
  std::unordered_map<std::uint64_t, int> edge_ids;
  std::vector<std::vector<int>> edge_triangles;
  for (size_t t = 0; t < nt; ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    const Eigen::Vector3d p[3] = {mesh.vertices[tri[0]], mesh.vertices[tri[1]],
                                  mesh.vertices[tri[2]]};
    const Eigen::Vector3d cross = (p[1] - p[0]).cross(p[2] - p[0]);
    const double len = cross.norm();
    n.face[t] = len > 0.0 ? Eigen::Vector3d(cross / len) : Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e1 = p[(k + 1) % 3] - p[k], e2 = p[(k + 2) % 3] - p[k];
      const double denom = e1.norm() * e2.norm();
      const double angle = denom > 0.0 ? std::acos(std::clamp(e1.dot(e2) / denom, -1.0, 1.0)) : 0.0;
      n.vertex[tri[k]] += angle * n.face[t];
      const std::uint64_t key = edge_key(tri[k], tri[(k + 1) % 3]);
      auto [it, inserted] = edge_ids.emplace(key, static_cast<int>(edge_triangles.size()));
      if (inserted) edge_triangles.emplace_back();
      edge_triangles[it->second].push_back(static_cast<int>(t));
      n.triangle_edge[3 * t + k] = it->second;
    }
  }
  n.edge.resize(edge_triangles.size());
  for (size_t e = 0; e < edge_triangles.size(); ++e) {
    n.edge[e].setZero();
    for (int t : edge_triangles[e]) n.edge[e] += n.face[t];
    if (edge_triangles[e].size() > 2)
      n.shared_edge_triangles.emplace(static_cast<int>(e), edge_triangles[e]);
  }
}

EmbreeSignedDistance::~EmbreeSignedDistance() = default;

void EmbreeSignedDistance::query(const Eigen::Vector3d* points, std::size_t count, double* values,
                                 Eigen::Vector3d* gradients) const {
  const TriangleMesh& mesh = mesh_query_->mesh();
  const Normals& n = *normals_;
  // Consecutive points are usually close (one character's points): the distance to the
  // previous point's closest triangle is an upper bound that lets Embree cull from the start.
  // The result does not depend on it (ties go to the lowest triangle index), so batches stay
  // deterministic.
  int previous_triangle = -1;
  for (std::size_t i = 0; i < count; ++i) {
    const Eigen::Vector3d& p = points[i];
    if (!p.allFinite()) {  // Embree would find no triangle and report +inf
      values[i] = std::numeric_limits<double>::quiet_NaN();
      if (gradients) gradients[i].setConstant(values[i]);
      continue;
    }
    double bound = std::numeric_limits<double>::infinity();
    if (previous_triangle >= 0) {
      const Eigen::Vector3i& t = mesh.triangles[previous_triangle];
      bound = std::sqrt(closest_point_on_triangle(p, mesh.vertices[t[0]], mesh.vertices[t[1]],
                                                  mesh.vertices[t[2]])
                            .squared_distance);
    }
    ClosestPointOnMesh c = mesh_query_->closest_point(p, bound);
    if (c.triangle < 0) c = mesh_query_->closest_point(p);
    if (c.triangle < 0) {  // only when Embree dropped every triangle as degenerate
      values[i] = std::numeric_limits<double>::infinity();
      if (gradients) gradients[i].setZero();
      continue;
    }
    previous_triangle = c.triangle;
    const Eigen::Vector3i& tri = mesh.triangles[c.triangle];
    Eigen::Vector3d feature_normal;
    const Eigen::Vector3d w = p - c.point;
    double sign;
    if (c.feature == TriangleFeature::kFace) {
      feature_normal = n.face[c.triangle];
      sign = w.dot(feature_normal) >= 0.0 ? 1.0 : -1.0;
    } else if (c.feature == TriangleFeature::kVertex) {
      feature_normal = n.vertex[tri[c.feature_index]];
      sign = w.dot(feature_normal) >= 0.0 ? 1.0 : -1.0;
    } else {
      const int edge = n.triangle_edge[3 * c.triangle + c.feature_index];
      feature_normal = n.edge[edge];
      auto shared = n.shared_edge_triangles.find(edge);
      if (shared == n.shared_edge_triangles.end()) {
        sign = w.dot(feature_normal) >= 0.0 ? 1.0 : -1.0;
      } else {
        const Eigen::Vector3d& a = mesh.vertices[tri[c.feature_index]];
        const Eigen::Vector3d& b = mesh.vertices[tri[(c.feature_index + 1) % 3]];
        sign = sign_at_shared_edge(mesh, n.face, shared->second, a, b, w);
        feature_normal = n.face[c.triangle];
      }
    }
    const double distance = std::sqrt(c.squared_distance);
    values[i] = sign * distance;
    if (gradients) {
      if (distance > 1e-12) {
        gradients[i] = sign * w / distance;
      } else {
        const double len = feature_normal.norm();
        gradients[i] = len > 0.0 ? Eigen::Vector3d(feature_normal / len) : n.face[c.triangle];
      }
    }
  }
}

std::size_t EmbreeSignedDistance::memory_bytes() const {
  const Normals& n = *normals_;
  return mesh_query_->memory_bytes() +
         (n.face.size() + n.vertex.size() + n.edge.size()) * sizeof(Eigen::Vector3d) +
         n.triangle_edge.size() * sizeof(int);
}

}  // namespace motionopt
