#include "geometry/cgal/cgal_signed_distance.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace motionopt {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Triangle = Kernel::Triangle_3;
using Triangles = std::vector<Triangle>;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, Triangles::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

}  // namespace

struct CgalSignedDistance::Impl {
  SolidMesh solid;
  Triangles triangles;                   // the union surface's non-degenerate triangles
  std::vector<Eigen::Vector3d> normals;  // unit, outward, per triangle
  std::unique_ptr<Tree> tree;
};

CgalSignedDistance::CgalSignedDistance(const TriangleMesh& input)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.solid = make_solid_mesh(input);
  const TriangleMesh& surface = m.solid.surface;
  for (const Eigen::Vector3i& t : surface.triangles) {
    const Eigen::Vector3d& a = surface.vertices[t[0]];
    const Eigen::Vector3d& b = surface.vertices[t[1]];
    const Eigen::Vector3d& c = surface.vertices[t[2]];
    const Eigen::Vector3d n = (b - a).cross(c - a);
    if (!(n.norm() > 0.0)) continue;  // CGAL's closest point needs a proper triangle
    m.triangles.emplace_back(Point(a.x(), a.y(), a.z()), Point(b.x(), b.y(), b.z()),
                             Point(c.x(), c.y(), c.z()));
    m.normals.push_back(n.normalized());
  }
  if (m.triangles.empty())
    throw std::invalid_argument("mesh-exact (CGAL) on mesh '" + input.source +
                                "': every triangle is degenerate");
  m.tree = std::make_unique<Tree>(m.triangles.begin(), m.triangles.end());
  m.tree->build();
  m.tree->accelerate_distance_queries();
  // Build the lazy KD-tree now, before any concurrent query.
  m.tree->closest_point(Point(0, 0, 0));
}

CgalSignedDistance::~CgalSignedDistance() = default;

void CgalSignedDistance::query(const Eigen::Vector3d* points, std::size_t count, double* values,
                               Eigen::Vector3d* gradients) const {
  const Impl& m = *impl_;
  for (std::size_t i = 0; i < count; ++i) {
    const Eigen::Vector3d& p = points[i];
    if (!p.allFinite()) {  // CGAL's exact predicates trap (SIGFPE) on NaN
      values[i] = std::numeric_limits<double>::quiet_NaN();
      if (gradients) gradients[i].setConstant(values[i]);
      continue;
    }
    const auto [c, primitive] = m.tree->closest_point_and_primitive(Point(p.x(), p.y(), p.z()));
    const Eigen::Vector3d w = p - Eigen::Vector3d(c.x(), c.y(), c.z());
    const double distance = w.norm();
    const double sign = m.solid.winding->inside(p) ? -1.0 : 1.0;
    values[i] = distance > 0.0 ? sign * distance : 0.0;
    if (!gradients) continue;
    gradients[i] = distance > 1e-12 ? Eigen::Vector3d(sign * w / distance)
                                    : m.normals[primitive - m.triangles.begin()];
  }
}

std::size_t CgalSignedDistance::memory_bytes() const {
  // Triangles, normals, the AABB tree about 150 B per primitive with the KD-tree (CGAL's
  // documentation), and the winding-number tree.
  const Impl& m = *impl_;
  return m.triangles.size() * (sizeof(Triangle) + sizeof(Eigen::Vector3d) + 150) +
         m.solid.winding->memory_bytes();
}

std::string CgalSignedDistance::report() const { return impl_->solid.report.summary(); }
const SolidMesh& CgalSignedDistance::solid() const { return impl_->solid; }
bool CgalSignedDistance::exact() const { return impl_->solid.report.closed_solid(); }

}  // namespace motionopt
