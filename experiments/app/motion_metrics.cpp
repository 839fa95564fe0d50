#include "experiments/app/motion_metrics.h"

#include <algorithm>

#include "kinematics/forward_kinematics.h"

namespace motionopt {

ContactMetrics contact_metrics(const Model& model, const MotionFrames& motion,
                               const BodyPoints& body_points, const SignedDistance& terrain) {
  ContactMetrics m;
  const int T = motion.num_frames(), B = model.num_bodies();
  if (T == 0) return m;
  BodyStates states;
  forward_kinematics(model, motion, states);
  const BodyPointLayout layout = make_body_point_layout(body_points, B);
  const int P = layout.num_points();
  std::vector<Vec3> world(static_cast<size_t>(T) * P);
  for (int t = 0; t < T; ++t)
    for (int p = 0; p < P; ++p) {
      const int b = layout.point_body[p];
      world[static_cast<size_t>(t) * P + p] =
          states.rotation(t, b) * layout.local[p] + states.position(t, b);
    }
  std::vector<double> phi(world.size());
  terrain.query(world.data(), world.size(), phi.data(), nullptr);

  const bool labelled = !motion.contacts.empty();
  auto contact = [&](int t, int b) { return labelled ? motion.contacts[t][b] : 0.0; };
  std::vector<int> feet;
  for (int b = 0; b < B; ++b)
    if (model.body(b).name.find("foot") != std::string::npos) feet.push_back(b);
  if (feet.empty())
    for (int b = 0; b < B; ++b) feet.push_back(b);

  double depth_sum = 0.0, gap_sum = 0.0;
  for (int t = 0; t < T; ++t) {
    double frame_depth = 0.0;
    for (int b = 0; b < B; ++b) {
      double closest = std::numeric_limits<double>::infinity();
      for (int p = layout.body_offset[b]; p < layout.body_offset[b + 1]; ++p) {
        const double v = phi[static_cast<size_t>(t) * P + p];
        frame_depth = std::max(frame_depth, -v);
        closest = std::min(closest, v);
      }
      if (contact(t, b) > 0.5 && layout.count(b) > 0) {
        gap_sum += std::max(0.0, closest);
        ++m.contact_frames;
      }
    }
    m.max_penetration_m = std::max(m.max_penetration_m, frame_depth);
    depth_sum += frame_depth;
  }
  for (int t = 0; t + 1 < T; ++t)
    for (int b : feet)
      if (contact(t, b) > 0.5 && contact(t + 1, b) > 0.5)
        m.foot_sliding_m += (states.position(t + 1, b) - states.position(t, b)).head<2>().norm();
  m.mean_penetration_m = depth_sum / T;
  m.contact_distance_m = m.contact_frames > 0 ? gap_sum / m.contact_frames : 0.0;
  return m;
}

nlohmann::json to_json(const ContactMetrics& m) {
  return {{"max_penetration_m", m.max_penetration_m},
          {"mean_penetration_m", m.mean_penetration_m},
          {"foot_sliding_m", m.foot_sliding_m},
          {"contact_distance_m", m.contact_distance_m},
          {"contact_frames", m.contact_frames}};
}

}  // namespace motionopt
