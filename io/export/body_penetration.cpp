#include "io/export/body_penetration.h"

#include <algorithm>

#include "geometry/character_points.h"

namespace motionopt {

std::vector<double> body_penetration_depths(const Model& model, const BodyStates& states,
                                            const SignedDistance& sdf,
                                            const PointSamplingOptions& options) {
  const int frames = states.num_frames, bodies = states.num_bodies;
  const std::vector<std::vector<Eigen::Vector3d>> local = sample_body_points(model, options);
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
