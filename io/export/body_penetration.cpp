#include "io/export/body_penetration.h"

#include <algorithm>

namespace motionopt {

std::vector<Vec3> body_sample_points(const Body& body, const PointSamplingOptions& options) {
  std::vector<Vec3> points;
  for (const Geom& geom : body.geoms) {
    std::vector<Eigen::Vector3d> local;
    switch (geom.type) {
      case GeomType::kSphere:
        local = sample_sphere(geom.size[0], options);
        break;
      case GeomType::kBox:
        local = sample_box(geom.size, options);
        break;
      case GeomType::kCapsule:
        local = sample_capsule(geom.size[0], geom.size[1], options);
        break;
      case GeomType::kCylinder:
        local = sample_cylinder(geom.size[0], geom.size[1], options);
        break;
      case GeomType::kMesh:
        break;
    }
    const Quat q = geom.quat.normalized();
    for (const Eigen::Vector3d& p : local) points.push_back(geom.pos + q * p);
  }
  return points;
}

std::vector<double> body_penetration_depths(const Model& model, const BodyStates& states,
                                            const SignedDistance& sdf,
                                            const PointSamplingOptions& options) {
  const int frames = states.num_frames, bodies = states.num_bodies;
  std::vector<std::vector<Vec3>> local(bodies);
  for (int b = 0; b < bodies; ++b) local[b] = body_sample_points(model.body(b), options);
  std::vector<double> depths(static_cast<size_t>(frames) * bodies, 0.0);
  std::vector<Vec3> world;
  std::vector<double> phi;
  for (int t = 0; t < frames; ++t) {
    for (int b = 0; b < bodies; ++b) {
      if (local[b].empty()) continue;
      world.resize(local[b].size());
      phi.resize(local[b].size());
      const Vec3& p = states.position(t, b);
      const Quat& q = states.rotation(t, b);
      for (size_t i = 0; i < local[b].size(); ++i) world[i] = p + q * local[b][i];
      sdf.query(world.data(), world.size(), phi.data(), nullptr);
      double deepest = 0.0;
      for (double v : phi) deepest = std::max(deepest, -v);
      depths[static_cast<size_t>(t) * bodies + b] = deepest;
    }
  }
  return depths;
}

}  // namespace motionopt
