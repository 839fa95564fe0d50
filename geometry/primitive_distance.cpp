#include "geometry/primitive_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "geometry/ellipsoid_distance.h"

namespace motionopt {
namespace {

using Eigen::Vector3d;

double sign_of(double x) { return x < 0.0 ? -1.0 : 1.0; }

double box_distance(const Vector3d& half, const Vector3d& p, Vector3d* g) {
  const Vector3d q = p.cwiseAbs() - half;
  int k = 0;
  const double largest = q.maxCoeff(&k);
  if (largest > 0.0) {
    const Vector3d m = q.cwiseMax(0.0);
    const double d = m.norm();
    if (g) *g = Vector3d(sign_of(p[0]) * m[0], sign_of(p[1]) * m[1], sign_of(p[2]) * m[2]) / d;
    return d;
  }
  if (g) *g = sign_of(p[k]) * Vector3d::Unit(k);
  return largest;
}

// The unit direction of (x, y) from the axis; +x on the axis itself.
Eigen::Vector2d radial(const Vector3d& p, double& rho) {
  rho = std::hypot(p[0], p[1]);
  if (rho > 0.0) return {p[0] / rho, p[1] / rho};
  return {1.0, 0.0};
}

double cylinder_distance(double r, double h, const Vector3d& p, Vector3d* g) {
  double rho = 0.0;
  const Eigen::Vector2d u = radial(p, rho);
  const double q0 = rho - r, q1 = std::abs(p[2]) - h;
  if (q0 > 0.0 || q1 > 0.0) {
    const double m0 = std::max(q0, 0.0), m1 = std::max(q1, 0.0);
    const double d = std::hypot(m0, m1);
    if (g) *g = Vector3d(u[0] * m0, u[1] * m0, sign_of(p[2]) * m1) / d;
    return d;
  }
  if (q0 > q1) {
    if (g) *g = Vector3d(u[0], u[1], 0.0);
    return q0;
  }
  if (g) *g = Vector3d(0.0, 0.0, sign_of(p[2]));
  return q1;
}

double capsule_distance(double r, double h, const Vector3d& p, Vector3d* g) {
  const Vector3d v = p - Vector3d(0.0, 0.0, std::clamp(p[2], -h, h));
  const double d = v.norm();
  if (g) *g = d > 0.0 ? Vector3d(v / d) : Vector3d::UnitX();
  return d - r;
}

double sphere_distance(double r, const Vector3d& p, Vector3d* g) {
  const double d = p.norm();
  if (g) *g = d > 0.0 ? Vector3d(p / d) : Vector3d::UnitZ();
  return d - r;
}

}  // namespace

bool is_analytic(SolidType type) {
  return type != SolidType::kMesh && type != SolidType::kHeightfield;
}

double solid_signed_distance(const Solid& solid, const Vector3d& p, Vector3d* gradient) {
  const Vector3d local = solid.to_local(p);
  const Eigen::Vector4d& s = solid.size;
  Vector3d g_local;
  Vector3d* g = gradient ? &g_local : nullptr;
  double d = 0.0;
  switch (solid.type) {
    case SolidType::kPlane:
      if (solid.bounded_plane()) {
        const Vector3d centre(0.0, 0.0, -0.5 * kPlaneSolidDepth);
        d = box_distance(Vector3d(s[0], s[1], 0.5 * kPlaneSolidDepth), local - centre, g);
      } else {
        d = local[2];
        g_local = Vector3d::UnitZ();
      }
      break;
    case SolidType::kBox:
      d = box_distance(s.head<3>(), local, g);
      break;
    case SolidType::kSphere:
      d = sphere_distance(s[0], local, g);
      break;
    case SolidType::kCapsule:
      d = capsule_distance(s[0], s[1], local, g);
      break;
    case SolidType::kCylinder:
      d = cylinder_distance(s[0], s[1], local, g);
      break;
    case SolidType::kEllipsoid:
      d = ellipsoid_signed_distance(s.head<3>(), local, g);
      break;
    default:
      throw std::logic_error(std::string("solid_signed_distance: ") + solid_type_name(solid.type) +
                             " has no analytic distance");
  }
  if (gradient) *gradient = solid.rot * g_local;
  return d;
}

void solid_bounding_sphere(const Solid& solid, Vector3d& centre, double& radius) {
  const Eigen::Vector4d& s = solid.size;
  centre = solid.pos;
  switch (solid.type) {
    case SolidType::kPlane:
      if (!solid.bounded_plane()) {
        radius = std::numeric_limits<double>::infinity();
        return;
      }
      centre = solid.to_world(Vector3d(0.0, 0.0, -0.5 * kPlaneSolidDepth));
      radius = Vector3d(s[0], s[1], 0.5 * kPlaneSolidDepth).norm();
      return;
    case SolidType::kBox:
      radius = s.head<3>().norm();
      return;
    case SolidType::kSphere:
      radius = s[0];
      return;
    case SolidType::kCapsule:
      radius = s[0] + s[1];
      return;
    case SolidType::kCylinder:
      radius = std::hypot(s[0], s[1]);
      return;
    case SolidType::kEllipsoid:
      radius = s.head<3>().maxCoeff();
      return;
    default:
      throw std::logic_error(std::string("solid_bounding_sphere: ") + solid_type_name(solid.type) +
                             " is not analytic");
  }
}

void solid_world_box(const Solid& solid, Vector3d& lo, Vector3d& hi) {
  const Eigen::Vector4d& s = solid.size;
  const Eigen::Matrix3d r = solid.rot.toRotationMatrix();
  const Vector3d axis = r.col(2);  // capsule and cylinder axis, world
  Vector3d centre = solid.pos, half;
  switch (solid.type) {
    case SolidType::kPlane:
      if (!solid.bounded_plane()) {
        hi = Vector3d::Constant(std::numeric_limits<double>::infinity());
        lo = -hi;
        return;
      }
      centre = solid.to_world(Vector3d(0.0, 0.0, -0.5 * kPlaneSolidDepth));
      half = r.cwiseAbs() * Vector3d(s[0], s[1], 0.5 * kPlaneSolidDepth);
      break;
    case SolidType::kBox:
      half = r.cwiseAbs() * s.head<3>();
      break;
    case SolidType::kSphere:
      half = Vector3d::Constant(s[0]);
      break;
    case SolidType::kCapsule:
      half = axis.cwiseAbs() * s[1] + Vector3d::Constant(s[0]);
      break;
    case SolidType::kCylinder:  // the rim circles: radius sqrt(1 - a_i^2) along axis i
      for (int i = 0; i < 3; ++i)
        half[i] = std::abs(axis[i]) * s[1] +
                  s[0] * std::sqrt(std::max(0.0, 1.0 - axis[i] * axis[i]));
      break;
    case SolidType::kEllipsoid:  // support function: |row_i of R diag(radii)|
      for (int i = 0; i < 3; ++i) half[i] = r.row(i).transpose().cwiseProduct(s.head<3>()).norm();
      break;
    default:
      throw std::logic_error(std::string("solid_world_box: ") + solid_type_name(solid.type) +
                             " is not analytic");
  }
  lo = centre - half;
  hi = centre + half;
}

}  // namespace motionopt
