#include "optim/approx_body_constraints.h"

#include <algorithm>
#include <limits>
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

namespace {

// The sole rule of one contact run [first, last] of body b (approx_body_constraints.h).
template <class Project>
BodyConstraint sole_constraint(const BodyStates& states, int b, int first, int last,
                               const std::vector<Vec3>& local,
                               const ApproxBodyConstraintOptions& options, const Project& project) {
  const double n = static_cast<double>(last - first + 1);
  // Mean pose: mean position, mean rotation (quaternions summed on one hemisphere).
  Vec3 mean_pos = Vec3::Zero();
  Eigen::Vector4d q_sum = Eigen::Vector4d::Zero();
  const Quat q0 = states.rotation(first, b);
  for (int t = first; t <= last; ++t) {
    mean_pos += states.position(t, b);
    Quat q = states.rotation(t, b);
    if (q.coeffs().dot(q0.coeffs()) < 0.0) q.coeffs() = -q.coeffs();
    q_sum += q.coeffs();
  }
  mean_pos /= n;
  Quat mean_rot;
  mean_rot.coeffs() = q_sum.normalized();
  double lowest = std::numeric_limits<double>::infinity();
  for (const Vec3& p : local) lowest = std::min(lowest, (mean_rot * p + mean_pos).z());
  BodyConstraint c;
  c.start_frame = first;
  c.end_frame = last;
  c.sole_radius = options.sole_radius;
  for (int i = 0; i < static_cast<int>(local.size()); ++i) {
    const double height = (mean_rot * local[i] + mean_pos).z() - lowest;
    if (height > options.sole_height) continue;
    Vec3 mean = Vec3::Zero();
    for (int t = first; t <= last; ++t) mean += states.rotation(t, b) * local[i] + states.position(t, b);
    c.sole_points.push_back(i);
    // The point keeps its height above the sole's lowest point: a point on the side of the
    // sole is held that far above the surface, not pulled into it.
    c.sole_targets.push_back(project(mean / n) + Vec3(0.0, 0.0, height));
    c.point += c.sole_targets.back();
  }
  c.point /= static_cast<double>(c.sole_points.size());  // never empty: the lowest point is in
  return c;
}

}  // namespace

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

  auto project = [&](const Vec3& p) {
    return parc ? parc_project_point(*terrain.heightfield, p) : projector.closest_point(p);
  };
  if (options.body_points && static_cast<int>(options.body_points->size()) != model.num_bodies())
    throw std::invalid_argument("compute_approx_body_constraints: body points for " +
                                std::to_string(options.body_points->size()) + " bodies, expected " +
                                std::to_string(model.num_bodies()));

  BodyConstraints constraints(model.num_bodies());
  auto add_body = [&](int b, bool use_geom_centre) {
    const std::vector<Geom>& geoms = model.body(b).geoms;
    const bool parc_rule = !geoms.empty() && (geoms[0].type == GeomType::kSphere ||
                                              geoms[0].type == GeomType::kBox);
    const std::vector<Vec3>* local =
        options.body_points && !parc_rule && !(*options.body_points)[b].empty()
            ? &(*options.body_points)[b]
            : nullptr;
    Vec3 offset = Vec3::Zero();
    if (use_geom_centre && !geoms.empty()) offset = geoms[0].pos;
    std::vector<bool> flags(T);
    for (int t = 0; t < T; ++t) flags[t] = contacts[t][b] > options.contact_threshold;
    for (const auto& [first, last] : contact_runs(flags, options.drop_final_single_frame_run)) {
      const double n = static_cast<double>(last - first + 1);
      if (!local) {
        Vec3 mean = Vec3::Zero();
        for (int t = first; t <= last; ++t) {
          mean += states.position(t, b) + states.rotation(t, b) * offset;
        }
        mean /= n;
        constraints[b].push_back({first, last, project(mean)});
        continue;
      }
      constraints[b].push_back(sole_constraint(states, b, first, last, *local, options, project));
    }
  };
  std::vector<int> named;
  for (const std::string& foot : options.feet)
    if (model.body_index(foot) >= 0) named.push_back(model.body_index(foot));
  const size_t num_feet = named.size();
  for (const std::string& hand : options.hands)
    if (model.body_index(hand) >= 0) named.push_back(model.body_index(hand));
  if (named.empty() && options.contact_bodies_when_unnamed && !model.spec().contact_bodies.empty()) {
    for (int b : model.contact_body_indices()) add_body(b, false);
    return constraints;
  }
  for (size_t k = 0; k < named.size(); ++k) add_body(named[k], k < num_feet);
  return constraints;
}

}  // namespace motionopt
