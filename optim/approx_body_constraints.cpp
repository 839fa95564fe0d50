#include "optim/approx_body_constraints.h"

#include <stdexcept>

#include "geometry/surface_projection.h"
#include "kinematics/forward_kinematics.h"
#include "optim/motion_problem.h"
#include "optim/parc_column_projection.h"

namespace motionopt {

std::vector<std::pair<int, int>> contact_runs(const std::vector<bool>& flags,
                                              bool drop_final_single_frame_run) {
  std::vector<std::pair<int, int>> runs;
  const int n = static_cast<int>(flags.size());
  for (int t = 0; t < n;) {
    if (!flags[t]) {
      ++t;
      continue;
    }
    int end = t;
    while (end + 1 < n && flags[end + 1]) ++end;
    runs.emplace_back(t, end);
    t = end + 1;
  }
  // PARC's split keeps the last group only when it has more than one index.
  if (drop_final_single_frame_run && !runs.empty() && runs.back().first == runs.back().second) {
    runs.pop_back();
  }
  return runs;
}

BodyConstraints compute_approx_body_constraints(const MotionFrames& motion, const Model& model,
                                                const Terrain& terrain,
                                                const ApproxBodyConstraintOptions& options) {
  validate_motion(model, motion, "compute_approx_body_constraints");
  if (terrain.mesh.triangles.empty()) {
    throw std::invalid_argument("compute_approx_body_constraints: terrain '" + terrain.source +
                                "' has no surface mesh to project onto");
  }
  const int T = motion.num_frames();
  BodyStates states;
  forward_kinematics(model, motion, states);
  const std::vector<std::vector<double>> contacts = align_contacts_to_bodies(model, motion);
  const bool parc = options.projection == ConstraintProjection::kParcColumnSgd;
  if (parc && !terrain.heightfield) {
    throw std::invalid_argument(
        "compute_approx_body_constraints: PARC's projection needs a "
        "heightfield terrain; '" +
        terrain.source + "' is a mesh");
  }
  const SurfaceProjector projector(terrain.mesh);

  BodyConstraints constraints(model.num_bodies());
  auto add_body = [&](const std::string& name, bool use_geom_centre) {
    const int b = model.body_index(name);
    if (b < 0) return;
    Vec3 offset = Vec3::Zero();
    if (use_geom_centre && !model.body(b).geoms.empty()) offset = model.body(b).geoms[0].pos;
    std::vector<bool> flags(T);
    for (int t = 0; t < T; ++t) flags[t] = contacts[t][b] > options.contact_threshold;
    for (const auto& [first, last] : contact_runs(flags, options.drop_final_single_frame_run)) {
      Vec3 mean = Vec3::Zero();
      for (int t = first; t <= last; ++t) {
        mean += states.position(t, b) + states.rotation(t, b) * offset;
      }
      mean /= static_cast<double>(last - first + 1);
      constraints[b].push_back(
          {first, last,
           parc ? parc_project_point(*terrain.heightfield, mean) : projector.closest_point(mean)});
    }
  };
  for (const std::string& foot : options.feet) add_body(foot, true);
  for (const std::string& hand : options.hands) add_body(hand, false);
  return constraints;
}

}  // namespace motionopt
