#include "geometry/primitives_signed_distance.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "geometry/primitive_distance.h"

namespace motionopt {

PrimitivesSignedDistance::PrimitivesSignedDistance(std::vector<Solid> solids,
                                                   const std::string& source)
    : solids_(std::move(solids)) {
  if (solids_.empty())
    throw std::invalid_argument("primitives SDF of '" + source + "': the scene has no solids");
  for (const Solid& s : solids_) {
    if (!is_analytic(s.type))
      throw std::invalid_argument(
          "primitives SDF of '" + source + "': " + s.name + " is a " + solid_type_name(s.type) +
          "; backend \"primitives\" takes only plane, box, sphere, capsule, cylinder and "
          "ellipsoid geoms (use \"vdb\", \"embree\" or \"mesh-exact\" for this scene)");
    Eigen::Vector3d centre;
    double radius = 0.0;
    solid_bounding_sphere(s, centre, radius);
    centres_.push_back(centre);
    radii_.push_back(radius);
  }
}

double PrimitivesSignedDistance::lower_bound(std::size_t i, const Eigen::Vector3d& p) const {
  if (std::isinf(radii_[i])) return solid_signed_distance(solids_[i], p, nullptr);
  return (p - centres_[i]).norm() - radii_[i];
}

double PrimitivesSignedDistance::query_one(const Eigen::Vector3d& p,
                                           Eigen::Vector3d* gradient) const {
  // The solid with the lowest bound first gives a good best value to skip the others by.
  std::size_t first = 0;
  double first_bound = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < solids_.size(); ++i) {
    const double bound = lower_bound(i, p);
    if (bound < first_bound) {
      first_bound = bound;
      first = i;
    }
  }
  double best = solid_signed_distance(solids_[first], p, gradient);
  Eigen::Vector3d g;
  for (std::size_t i = 0; i < solids_.size(); ++i) {
    if (i == first || !(lower_bound(i, p) < best)) continue;
    const double d = solid_signed_distance(solids_[i], p, gradient ? &g : nullptr);
    if (d < best) {
      best = d;
      if (gradient) *gradient = g;
    }
  }
  return best;
}

void PrimitivesSignedDistance::query(const Eigen::Vector3d* points, std::size_t count,
                                     double* values, Eigen::Vector3d* gradients) const {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < count; ++k) {
    if (!points[k].allFinite()) {
      values[k] = nan;
      if (gradients) gradients[k].setConstant(nan);
      continue;
    }
    values[k] = query_one(points[k], gradients ? &gradients[k] : nullptr);
  }
}

std::size_t PrimitivesSignedDistance::memory_bytes() const {
  return solids_.capacity() * sizeof(Solid) + centres_.capacity() * sizeof(Eigen::Vector3d) +
         radii_.capacity() * sizeof(double);
}

}  // namespace motionopt
