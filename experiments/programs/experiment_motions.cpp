#include "experiments/programs/experiment_motions.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "experiments/app/config.h"
#include "experiments/programs/experiment_output.h"
#include "experiments/programs/sample_points.h"
#include "io/json_motion_file.h"
#include "kinematics/forward_kinematics.h"
#include "kinematics/mjcf_loader.h"
#include "optim/adam.h"
#include "optim/motion_objective.h"

namespace motionopt::experiments {

nlohmann::json read_json_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

ParcCase load_parc_case(const std::string& dir, const Model& model) {
  ParcCase c;
  c.dir = dir;
  c.name = std::filesystem::path(dir).filename().string();
  if (c.name.empty()) c.name = std::filesystem::path(dir).parent_path().filename().string();
  const MotionFile input = read_json_motion_file(dir + "/input.json", model);
  if (!input.terrain) throw std::runtime_error(dir + "/input.json: no terrain_data");
  c.input = input.motion;
  c.heightfield = *input.terrain;
  c.parc_opt = read_json_motion_file(dir + "/parc_opt.json", model).motion;
  c.body_points = read_body_points_json(dir + "/body_points.json", &model);
  c.constraints =
      read_body_constraints_json(dir + "/constraints.json", model, c.input.num_frames());
  const Config yaml = load_config(dir + "/weights.yaml");  // PARC's keys
  c.weights = yaml.weights;
  c.num_iters = yaml.num_iters;
  c.step_size = yaml.step_size;
  c.reference = read_json_file(dir + "/reference.json");
  return c;
}

std::vector<std::string> shared_case_dirs() {
  std::vector<std::string> dirs;
  const auto root = std::filesystem::path(shared_dir()) / "parc" / "cases";
  if (!std::filesystem::is_directory(root)) return dirs;
  for (const auto& e : std::filesystem::directory_iterator(root)) {
    if (std::filesystem::exists(e.path() / "reference.json")) dirs.push_back(e.path().string());
  }
  std::sort(dirs.begin(), dirs.end());
  return dirs;
}

Model load_humanoid() { return load_mjcf(shared_dir() + "/parc/humanoid.xml"); }

BodyPoints humanoid_body_points() {
  return read_body_points_json(shared_dir() + "/parc/cases/sfu/body_points.json");
}

MotionFrames ping_pong(const MotionFrames& motion, int frames) {
  const int n = motion.num_frames();
  if (n == 0) throw std::invalid_argument("ping_pong: empty motion");
  MotionFrames out;
  out.fps = motion.fps;
  out.loop_mode = LoopMode::kClamp;
  const int period = n > 1 ? 2 * (n - 1) : 1;
  for (int t = 0; t < frames; ++t) {
    int k = t % period;
    if (k >= n) k = period - k;
    out.root_pos.push_back(motion.root_pos[k]);
    out.root_rot.push_back(motion.root_rot[k]);
    out.joint_rot.push_back(motion.joint_rot[k]);
    if (!motion.contacts.empty()) out.contacts.push_back(motion.contacts[k]);
  }
  return out;
}

MotionFrames place_motion(const MotionFrames& motion, double yaw, const Eigen::Vector2d& start_xy,
                          double dz) {
  MotionFrames out = motion;
  if (motion.root_pos.empty()) return out;
  const Quat turn(Eigen::AngleAxisd(yaw, Vec3::UnitZ()));
  const Vec3 pivot(motion.root_pos[0].x(), motion.root_pos[0].y(), 0.0);
  const Vec3 target(start_xy.x(), start_xy.y(), dz);
  for (int t = 0; t < motion.num_frames(); ++t) {
    out.root_pos[t] = turn * (motion.root_pos[t] - pivot) + target;
    out.root_rot[t] = (turn * motion.root_rot[t]).normalized();
  }
  return out;
}

BodyPoints densify(const BodyPoints& points, int factor) {
  BodyPoints out(points.size());
  Rng rng(12345);
  for (size_t b = 0; b < points.size(); ++b) {
    for (int k = 0; k < factor; ++k) {
      for (const auto& p : points[b]) {
        out[b].push_back(k == 0 ? p : Vec3(p + 0.01 * rng.uniform() * rng.unit_vector()));
      }
    }
  }
  return out;
}

ContactMeasures measure_contacts(const Model& model, const BodyPoints& points,
                                 const MotionFrames& motion, const SignedDistance& exact) {
  BodyStates states;
  forward_kinematics(model, motion, states);
  const int T = motion.num_frames(), B = model.num_bodies();
  ContactMeasures m;
  m.max_depth_per_frame.assign(T, 0.0);
  m.contact_gap_per_frame.assign(T, 0.0);
  std::vector<double> body_min_phi(static_cast<size_t>(T) * B, 1e300);
  long long total_points = 0, inside = 0;
  for (int t = 0; t < T; ++t) {
    std::vector<Vec3> world;
    std::vector<int> owner;
    for (int b = 0; b < B && b < static_cast<int>(points.size()); ++b) {
      for (const auto& q : points[b]) {
        world.push_back(states.rotation(t, b) * q + states.position(t, b));
        owner.push_back(b);
      }
    }
    std::vector<double> phi(world.size());
    exact.query(world.data(), world.size(), phi.data(), nullptr);
    for (size_t i = 0; i < phi.size(); ++i) {
      const double depth = std::max(0.0, -phi[i]);
      m.max_depth_per_frame[t] = std::max(m.max_depth_per_frame[t], depth);
      m.penetration_sum += depth;
      inside += phi[i] < 0;
      double& mn = body_min_phi[static_cast<size_t>(t) * B + owner[i]];
      mn = std::min(mn, phi[i]);
    }
    total_points += static_cast<long long>(phi.size());
  }
  for (double d : m.max_depth_per_frame) m.max_depth = std::max(m.max_depth, d);
  m.penetrating_fraction = total_points ? static_cast<double>(inside) / total_points : 0.0;
  const auto& c = motion.contacts;
  const bool per_body = !c.empty() && static_cast<int>(c[0].size()) == B;
  if (per_body) {
    double gap = 0.0;
    for (int t = 0; t < T; ++t) {
      int in_frame = 0;
      for (int b = 0; b < B; ++b) {
        if (c[t][b] <= 0.5 || points[b].empty()) continue;
        const double g = std::max(0.0, body_min_phi[static_cast<size_t>(t) * B + b]);
        gap += g;
        m.contact_gap_per_frame[t] += g;
        ++in_frame;
        ++m.contact_count;
        if (t + 1 < T && c[t + 1][b] > 0.5) {
          const Vec3 step = states.position(t + 1, b) - states.position(t, b);
          m.sliding_distance += step.head<2>().norm();
        }
      }
      if (in_frame) m.contact_gap_per_frame[t] /= in_frame;
    }
    m.contact_gap_mean = m.contact_count ? gap / m.contact_count : 0.0;
  }
  return m;
}

OptimizationResult optimize(MotionProblem& problem, const MotionFrames& source, int iters,
                            double step_size) {
  const Model& model = problem.model();
  OptimizationResult r;
  MotionObjective objective(problem);
  AdamOptions adam;
  adam.max_iterations = iters;
  adam.learning_rate = step_size;
  adam.callback = [&](const AdamIterationSummary& it) {
    if (it.iteration == 0) r.initial = objective.last().losses;
    return true;
  };
  std::vector<double> x;
  pack_params(params_from_motion(model, source), x);
  const AdamSummary summary = adam_minimize(objective, adam, x);
  if (summary.termination == AdamTermination::kNumericalFailure) r.error = summary.message;
  r.iterations = summary.iterations;
  r.seconds = summary.total_seconds;
  unpack_params(x.data(), problem.num_frames(), model.num_dofs(), r.params);
  const Evaluation last = problem.evaluate(r.params, nullptr);
  r.final = last.losses;
  if (iters == 0) r.initial = last.losses;
  r.motion = motion_from_params(model, r.params, source);
  return r;
}

}  // namespace motionopt::experiments
