// Shared fixtures of the optim tests: a small character built in code, random motions,
// analytic terrains, a central finite-difference checker and PARC case readers.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "geometry/heightfield.h"
#include "geometry/signed_distance.h"
#include "kinematics/body_constraint.h"
#include "kinematics/mjcf_loader.h"
#include "kinematics/motion.h"
#include "optim/body_point_layout.h"
#include "optim/loss_weights.h"

namespace motionopt::testing {

// Root (sphere) -> thigh (spherical, capsule) -> foot (hinge, box); root -> arm (spherical,
// sphere with offset) -> hand (fixed, sphere).
inline Model make_test_model() {
  ModelSpec spec;
  spec.name = "test";
  auto add = [&](const std::string& name, int parent, JointType joint, Vec3 pos, Geom geom) {
    Body b;
    b.name = name;
    b.parent = parent;
    b.joint = joint;
    b.local_pos = pos;
    b.local_rot = Quat(Eigen::AngleAxisd(0.3 * spec.bodies.size(), Vec3(1, 2, 3).normalized()));
    b.hinge_axis = Vec3(0.2, 1.0, 0.1).normalized();
    b.geoms.push_back(geom);
    spec.bodies.push_back(b);
  };
  Geom sphere;
  sphere.type = GeomType::kSphere;
  sphere.size = Vec3(0.1, 0, 0);
  Geom capsule;
  capsule.type = GeomType::kCapsule;
  capsule.size = Vec3(0.05, 0.2, 0);
  Geom box;
  box.type = GeomType::kBox;
  box.size = Vec3(0.1, 0.05, 0.03);
  box.pos = Vec3(0.05, 0, -0.02);
  Geom offset_sphere = sphere;
  offset_sphere.size = Vec3(0.04, 0, 0);
  offset_sphere.pos = Vec3(0.0, 0.05, -0.1);
  add("pelvis", -1, JointType::kRoot, Vec3::Zero(), sphere);
  add("thigh", 0, JointType::kSpherical, Vec3(0.1, 0.0, -0.1), capsule);
  add("foot", 1, JointType::kHinge, Vec3(0.0, 0.0, -0.4), box);
  add("arm", 0, JointType::kSpherical, Vec3(0.0, 0.2, 0.3), offset_sphere);
  add("hand", 3, JointType::kFixed, Vec3(0.0, 0.0, -0.25), sphere);
  assign_dof_layout(spec);
  return Model(spec);
}

// Body points: 24 for the box body (the sole rule reads the first 18), 6 for the others.
inline BodyPoints make_test_body_points(const Model& model, unsigned seed = 3) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  BodyPoints points(model.num_bodies());
  for (int b = 0; b < model.num_bodies(); ++b) {
    const int n = model.body(b).geoms[0].type == GeomType::kBox ? 24 : 6;
    for (int i = 0; i < n; ++i) points[b].push_back(Vec3(u(rng), u(rng), u(rng)));
  }
  return points;
}

// A motion near z = height: smooth drift plus noise; contacts in [0, 1] (some exact 0, 1).
inline MotionFrames random_motion(const Model& model, int frames, unsigned seed,
                                  double height = 0.45, double noise = 0.05) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  MotionParams p = MotionParams::zeros(frames, model.num_dofs());
  for (int t = 0; t < frames; ++t) {
    p.root_pos.row(t) << 0.05 * t + noise * n(rng), 0.02 * t + noise * n(rng),
        height + noise * n(rng);
    for (int k = 0; k < 3; ++k) p.root_exp_map(t, k) = 0.4 + 0.1 * t * (k == 2) + 0.2 * n(rng);
    for (int d = 0; d < model.num_dofs(); ++d) p.joint_dof(t, d) = 0.3 * n(rng) + 0.05 * t;
  }
  MotionFrames like;
  like.fps = 30.0;
  like.root_pos.resize(frames);
  like.root_rot.resize(frames);
  like.joint_rot.assign(frames, std::vector<Quat>(model.num_bodies() - 1));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  like.contacts.assign(frames, std::vector<double>(model.num_bodies(), 0.0));
  for (int t = 0; t < frames; ++t)
    for (int b = 0; b < model.num_bodies(); ++b) {
      const double r = u(rng);
      like.contacts[t][b] = r < 0.25 ? 0.0 : (r > 0.75 ? 1.0 : r);
    }
  return motion_from_params(model, p, like);
}

inline MotionParams perturbed(const MotionParams& p, double scale, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, scale);
  MotionParams q = p;
  for (double* m : {q.root_pos.data(), q.root_exp_map.data(), q.joint_dof.data()}) (void)m;
  for (int i = 0; i < q.root_pos.size(); ++i) q.root_pos.data()[i] += n(rng);
  for (int i = 0; i < q.root_exp_map.size(); ++i) q.root_exp_map.data()[i] += n(rng);
  for (int i = 0; i < q.joint_dof.size(); ++i) q.joint_dof.data()[i] += n(rng);
  return q;
}

// Constraints on the box body (sole rule), the offset sphere (centre rule) and the capsule
// (ignored by PARC).
inline BodyConstraints make_test_constraints(const Model& model, int frames) {
  BodyConstraints c(model.num_bodies());
  c[model.require_body("foot")].push_back({1, frames / 2, Vec3(0.3, 0.1, 0.05)});
  c[model.require_body("arm")].push_back({2, frames - 3, Vec3(0.2, 0.4, 0.6)});
  c[model.require_body("arm")].push_back({frames - 2, frames + 5, Vec3(0.5, 0.5, 0.5)});
  c[model.require_body("thigh")].push_back({0, 3, Vec3(0.1, 0.1, 0.1)});
  return c;
}

// phi = n . x - d (unit n).
class PlaneSdf : public SignedDistance {
 public:
  PlaneSdf(Vec3 normal, double offset) : n_(normal.normalized()), d_(offset) {}
  void query(const Vec3* p, std::size_t count, double* v, Vec3* g) const override {
    for (std::size_t i = 0; i < count; ++i) {
      v[i] = n_.dot(p[i]) - d_;
      if (g) g[i] = n_;
    }
  }
  std::string name() const override { return "test-plane"; }
  std::size_t memory_bytes() const override { return 0; }

 private:
  Vec3 n_;
  double d_;
};

// A solid ball (a hill when its centre is below ground): phi = |x - c| - r.
class BallSdf : public SignedDistance {
 public:
  BallSdf(Vec3 centre, double radius) : c_(centre), r_(radius) {}
  void query(const Vec3* p, std::size_t count, double* v, Vec3* g) const override {
    for (std::size_t i = 0; i < count; ++i) {
      const Vec3 d = p[i] - c_;
      v[i] = d.norm() - r_;
      if (g) g[i] = d.normalized();
    }
  }
  std::string name() const override { return "test-ball"; }
  std::size_t memory_bytes() const override { return 0; }

 private:
  Vec3 c_;
  double r_;
};

// Steps of random height around z ~ 0.4 under the random motions.
inline Heightfield make_test_heightfield(unsigned seed = 5) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.25, 0.55);
  Heightfield hf;
  hf.nx = 12;
  hf.ny = 12;
  hf.dx = 0.25;
  hf.min_point = Eigen::Vector2d(-1.0, -1.0);
  for (int i = 0; i < hf.nx * hf.ny; ++i) hf.heights.push_back(u(rng));
  return hf;
}

// Flattened (root_pos, root_exp_map, joint_dof) views.
inline std::vector<double*> blocks(MotionParams& p) {
  return {p.root_pos.data(), p.root_exp_map.data(), p.joint_dof.data()};
}
inline std::vector<int> block_sizes(const MotionParams& p) {
  return {static_cast<int>(p.root_pos.size()), static_cast<int>(p.root_exp_map.size()),
          static_cast<int>(p.joint_dof.size())};
}

// ---- PARC cases -------------------------------------------------------------------------
inline std::string shared_dir() { return MOTIONOPT_SHARED_DIR; }
inline std::string case_dir(const std::string& name) {
  return shared_dir() + "/parc/cases/" + name;
}

inline nlohmann::json read_json(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw std::runtime_error(path + ": cannot open");
  return nlohmann::json::parse(file);
}
inline Vec3 vec3(const nlohmann::json& v) {
  return Vec3(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
}
inline Quat quat_xyzw(const nlohmann::json& q) {
  return Quat(q[3].get<double>(), q[0].get<double>(), q[1].get<double>(), q[2].get<double>());
}
inline MotionFrames motion_from_json(const nlohmann::json& md) {
  MotionFrames m;
  m.fps = md["fps"].get<double>();
  for (const auto& p : md["root_pos"]) m.root_pos.push_back(vec3(p));
  for (const auto& q : md["root_rot"]) m.root_rot.push_back(quat_xyzw(q));
  for (const auto& frame : md["joint_rot"]) {
    std::vector<Quat> rots;
    for (const auto& q : frame) rots.push_back(quat_xyzw(q));
    m.joint_rot.push_back(rots);
  }
  if (md.contains("body_contacts") && !md["body_contacts"].is_null())
    for (const auto& frame : md["body_contacts"])
      m.contacts.push_back(frame.get<std::vector<double>>());
  return m;
}
inline Heightfield heightfield_from_json(const nlohmann::json& td) {
  Heightfield hf;
  const auto& rows = td["hf"];
  hf.nx = static_cast<int>(rows.size());
  hf.ny = static_cast<int>(rows[0].size());
  for (const auto& row : rows)
    for (const auto& h : row) hf.heights.push_back(h.get<double>());
  hf.min_point =
      Eigen::Vector2d(td["min_point"][0].get<double>(), td["min_point"][1].get<double>());
  hf.dx = td["dx"].get<double>();
  return hf;
}
inline BodyPoints body_points_from_json(const nlohmann::json& j) {
  BodyPoints points;
  for (const auto& body : j) {
    points.emplace_back();
    for (const auto& p : body) points.back().push_back(vec3(p));
  }
  return points;
}
inline BodyConstraints constraints_from_json(const nlohmann::json& j) {
  BodyConstraints c;
  for (const auto& body : j) {
    c.emplace_back();
    for (const auto& e : body)
      c.back().push_back(
          {e["start_frame"].get<int>(), e["end_frame"].get<int>(), vec3(e["point"])});
  }
  return c;
}
// weights.yaml is flat "key: number" lines.
inline std::map<std::string, double> read_flat_yaml(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw std::runtime_error(path + ": cannot open");
  std::map<std::string, double> out;
  std::string line;
  while (std::getline(file, line)) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    out[line.substr(0, colon)] = std::stod(line.substr(colon + 1));
  }
  return out;
}
inline LossWeights weights_from_yaml(const std::map<std::string, double>& y) {
  LossWeights w;
  w.w_root_pos = y.at("w_root_pos");
  w.w_root_rot = y.at("w_root_rot");
  w.w_joint_rot = y.at("w_joint_rot");
  w.w_smoothness = y.at("w_smoothness");
  w.w_penetration = y.at("w_penetration");
  w.w_contact = y.at("w_contact");
  w.w_sliding = y.at("w_sliding");
  w.w_body_constraints = y.at("w_body_constraints");
  w.w_jerk = y.at("w_jerk");
  w.max_jerk = y.at("max_jerk");
  return w;
}

struct ParcCase {
  std::string name;
  Model model;
  MotionFrames input, parc_opt;
  Heightfield heightfield;
  BodyPoints body_points;
  BodyConstraints constraints;
  std::map<std::string, double> yaml;
  LossWeights weights;
  nlohmann::json reference;
};
inline ParcCase load_parc_case(const std::string& name) {
  const std::string dir = case_dir(name);
  const nlohmann::json input = read_json(dir + "/input.json");
  ParcCase c{name,
             load_mjcf(shared_dir() + "/parc/humanoid.xml"),
             motion_from_json(input["motion_data"]),
             motion_from_json(read_json(dir + "/parc_opt.json")["motion_data"]),
             heightfield_from_json(input["terrain_data"]),
             body_points_from_json(read_json(dir + "/body_points.json")),
             constraints_from_json(read_json(dir + "/constraints.json")),
             read_flat_yaml(dir + "/weights.yaml"),
             {},
             read_json(dir + "/reference.json")};
  c.weights = weights_from_yaml(c.yaml);
  return c;
}

}  // namespace motionopt::testing
