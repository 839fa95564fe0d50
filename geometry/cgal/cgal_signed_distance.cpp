#include "geometry/cgal/cgal_signed_distance.h"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace motionopt {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Side = CGAL::Side_of_triangle_mesh<Mesh, Kernel>;
using Tree = Side::AABB_tree;
namespace PMP = CGAL::Polygon_mesh_processing;

std::string where(const TriangleMesh& mesh) {
  return "mesh-exact (CGAL) on mesh '" + mesh.source + "'";
}

// Returns false when the soup does not form a closed manifold mesh.
bool soup_to_closed_mesh(std::vector<Point> points, std::vector<std::array<std::size_t, 3>> soup,
                         Mesh& out, std::string& why) {
  if (!PMP::is_polygon_soup_a_polygon_mesh(soup)) {
    why = "its triangles do not form a manifold, consistently oriented polygon mesh";
    return false;
  }
  out.clear();
  PMP::polygon_soup_to_polygon_mesh(points, soup, out);
  std::size_t border = 0;
  for (auto h : out.halfedges())
    if (out.is_border(h)) ++border;
  if (border > 0) {
    why = std::to_string(border) + " border edges (open surface)";
    return false;
  }
  return true;
}

}  // namespace

struct CgalSignedDistance::Impl {
  Mesh mesh;
  std::unique_ptr<Tree> tree;
  std::unique_ptr<Side> side;
};

CgalSignedDistance::CgalSignedDistance(const TriangleMesh& input)
    : impl_(std::make_unique<Impl>()) {
  if (input.vertices.empty() || input.triangles.empty())
    throw std::invalid_argument(where(input) + ": vertices and triangles must not be empty");
  std::vector<Point> points;
  points.reserve(input.vertices.size());
  for (const Eigen::Vector3d& v : input.vertices) points.emplace_back(v.x(), v.y(), v.z());
  std::vector<std::array<std::size_t, 3>> soup;
  soup.reserve(input.triangles.size());
  for (const Eigen::Vector3i& t : input.triangles) {
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || static_cast<std::size_t>(t[k]) >= points.size())
        throw std::invalid_argument(where(input) + ": a triangle indexes vertex " +
                                    std::to_string(t[k]) + " of " + std::to_string(points.size()));
    soup.push_back({static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]),
                    static_cast<std::size_t>(t[2])});
  }
  std::string why;
  if (!soup_to_closed_mesh(points, soup, impl_->mesh, why)) {
    // Unwelded duplicates are a common reason for an open mesh: weld once and retry.
    PMP::merge_duplicate_points_in_polygon_soup(points, soup);
    std::string why_welded;
    if (!soup_to_closed_mesh(points, soup, impl_->mesh, why_welded))
      throw std::invalid_argument(where(input) +
                                  ": expected a closed triangle mesh (the sign "
                                  "comes from Side_of_triangle_mesh), got " +
                                  why + "; after welding identical vertices: " + why_welded);
  }
  Mesh& m = impl_->mesh;
  impl_->tree = std::make_unique<Tree>(faces(m).first, faces(m).second, m);
  impl_->tree->build();
  impl_->tree->accelerate_distance_queries();
  // Build the lazy KD-tree now, before any concurrent query.
  impl_->tree->closest_point(Point(0, 0, 0));
  impl_->side = std::make_unique<Side>(*impl_->tree);
}

CgalSignedDistance::~CgalSignedDistance() = default;

void CgalSignedDistance::query(const Eigen::Vector3d* points, std::size_t count, double* values,
                               Eigen::Vector3d* gradients) const {
  const Mesh& m = impl_->mesh;
  for (std::size_t i = 0; i < count; ++i) {
    const Eigen::Vector3d& p = points[i];
    if (!p.allFinite()) {  // CGAL's exact predicates trap (SIGFPE) on NaN
      values[i] = std::numeric_limits<double>::quiet_NaN();
      if (gradients) gradients[i].setConstant(values[i]);
      continue;
    }
    const Point q(p.x(), p.y(), p.z());
    const auto [c, face] = impl_->tree->closest_point_and_primitive(q);
    const Eigen::Vector3d closest(c.x(), c.y(), c.z());
    const Eigen::Vector3d w = p - closest;
    const double distance = w.norm();
    const CGAL::Bounded_side side = (*impl_->side)(q);
    const double sign = side == CGAL::ON_BOUNDED_SIDE ? -1.0 : 1.0;
    values[i] = side == CGAL::ON_BOUNDARY ? 0.0 : sign * distance;
    if (!gradients) continue;
    if (distance > 1e-12 && side != CGAL::ON_BOUNDARY) {
      gradients[i] = sign * w / distance;
    } else {
      Eigen::Vector3d v[3];
      int k = 0;
      for (auto vd : vertices_around_face(m.halfedge(face), m)) {
        const Point& pt = m.point(vd);
        v[k++] = Eigen::Vector3d(pt.x(), pt.y(), pt.z());
      }
      gradients[i] = (v[1] - v[0]).cross(v[2] - v[0]).normalized();
    }
  }
}

std::size_t CgalSignedDistance::memory_bytes() const {
  // Surface_mesh: a point and a halfedge per vertex, 2 halfedges per edge, a face record;
  // the AABB tree about 150 B per primitive with the KD-tree (CGAL's documentation).
  const Mesh& m = impl_->mesh;
  return m.number_of_vertices() * (sizeof(Point) + 8) + m.number_of_halfedges() * 16 +
         m.number_of_faces() * (8 + 150);
}

}  // namespace motionopt
