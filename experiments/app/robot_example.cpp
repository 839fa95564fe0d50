#include "experiments/app/robot_example.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <random>
#include <sstream>

#include "geometry/heightfield.h"
#include "geometry/heightfield_mesh.h"
#include "geometry/mesh_io.h"
#include "io/atomic_file.h"
#include "io/motion_file.h"
#include "kinematics/mjcf_loader.h"
#include "kinematics/motion.h"

namespace motionopt {
namespace {
namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;
constexpr double kFps = 30.0;
constexpr double kThigh = 0.35, kShank = 0.35;                    // hip to knee, knee to ankle
constexpr double kAnkleHeight = 0.06;                             // ankle above the sole
constexpr double kHipDrop = 0.06;                                 // hip below the pelvis origin
constexpr double kPelvisHeight = kAnkleHeight + 0.65 + kHipDrop;  // standing, knees bent a little

struct Link {
  std::string name, parent;
  Vec3 pos;          // in the parent frame
  std::string axis;  // hinge axis ("" for the root)
  double lower = 0, upper = 0;
  Vec3 half;         // link mesh: a box of these half sizes ...
  Vec3 centre;       // ... centred here in the link frame (zero half sizes: no mesh)
  bool cad_defects;  // a fin on an edge and a bow tie at a vertex (non-manifold)
};

std::vector<Link> robot_links() {
  const Vec3 none = Vec3::Zero();
  std::vector<Link> links = {
      {"pelvis", "", Vec3(0, 0, kPelvisHeight), "", 0, 0, Vec3(0.08, 0.12, 0.06), Vec3(0, 0, 0),
       true},
      {"waist_yaw_link", "pelvis", Vec3(0, 0, 0.08), "0 0 1", -2.6, 2.6, none, none, false},
      {"waist_roll_link", "waist_yaw_link", Vec3(0, 0, 0.02), "1 0 0", -0.5, 0.5, none, none,
       false},
      {"torso_link", "waist_roll_link", Vec3(0, 0, 0.02), "0 1 0", -0.5, 0.5,
       Vec3(0.08, 0.14, 0.16), Vec3(0, 0, 0.18), true},
      {"head_link", "torso_link", Vec3(0, 0, 0.38), "0 0 1", -1.0, 1.0, Vec3(0.07, 0.07, 0.08),
       Vec3(0, 0, 0.08), false},
  };
  for (const int side : {1, -1}) {
    const std::string s = side > 0 ? "left_" : "right_";
    const std::vector<Link> leg = {
        {s + "hip_pitch_link", "pelvis", Vec3(0, 0.1 * side, -kHipDrop), "0 1 0", -2.5, 2.8,
         Vec3(0.04, 0.04, 0.04), none, false},
        {s + "hip_roll_link", s + "hip_pitch_link", Vec3::Zero(), "1 0 0", -0.5, 0.5, none, none,
         false},
        {s + "hip_yaw_link", s + "hip_roll_link", Vec3::Zero(), "0 0 1", -2.7, 2.7,
         Vec3(0.05, 0.05, 0.15), Vec3(0, 0, -0.17), side > 0},
        {s + "knee_link", s + "hip_yaw_link", Vec3(0, 0, -kThigh), "0 1 0", 0.0, 2.8,
         Vec3(0.045, 0.045, 0.15), Vec3(0, 0, -0.17), side < 0},
        {s + "ankle_pitch_link", s + "knee_link", Vec3(0, 0, -kShank), "0 1 0", -0.87, 0.52, none,
         none, false},
        // The foot: its sole is kAnkleHeight below the ankle.
        {s + "ankle_roll_link", s + "ankle_pitch_link", Vec3::Zero(), "1 0 0", -0.26, 0.26,
         Vec3(0.11, 0.05, 0.02), Vec3(0.03, 0, -kAnkleHeight + 0.02), true},
    };
    links.insert(links.end(), leg.begin(), leg.end());
    const std::vector<Link> arm = {
        {s + "shoulder_pitch_link", "torso_link", Vec3(0, 0.19 * side, 0.3), "0 1 0", -3.1, 2.6,
         Vec3(0.04, 0.04, 0.04), none, false},
        {s + "shoulder_roll_link", s + "shoulder_pitch_link", Vec3::Zero(), "1 0 0",
         side > 0 ? -1.6 : -2.2, side > 0 ? 2.2 : 1.6, none, none, false},
        {s + "shoulder_yaw_link", s + "shoulder_roll_link", Vec3::Zero(), "0 0 1", -2.6, 2.6,
         Vec3(0.035, 0.035, 0.1), Vec3(0, 0, -0.12), side > 0},
        {s + "elbow_link", s + "shoulder_yaw_link", Vec3(0, 0, -0.24), "0 1 0", -1.0, 2.1,
         Vec3(0.03, 0.03, 0.09), Vec3(0, 0, -0.1), false},
        {s + "wrist_roll_link", s + "elbow_link", Vec3(0, 0, -0.2), "0 0 1", -1.97, 1.97, none,
         none, false},
        {s + "wrist_pitch_link", s + "wrist_roll_link", Vec3::Zero(), "0 1 0", -1.6, 1.6,
         Vec3(0.02, 0.04, 0.05), Vec3(0, 0, -0.05), side < 0},
    };
    links.insert(links.end(), arm.begin(), arm.end());
  }
  return links;
}

// A closed box, counter-clockwise from outside; with cad_defects also a fin (a triangle on a
// bottom edge, folded inwards: three faces on one edge) and a bow tie (two triangles meeting
// a top corner at one vertex only, lying on the top face): non-manifold, every face real.
TriangleMesh link_mesh(const Link& link) {
  TriangleMesh m;
  const Vec3& h = link.half;
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back(link.centre + Vec3((i & 1 ? 1 : -1) * h.x(), (i & 2 ? 1 : -1) * h.y(),
                                            (i & 4 ? 1 : -1) * h.z()));
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.emplace_back(q[0], q[1], q[2]);
    m.triangles.emplace_back(q[0], q[2], q[3]);
  }
  if (link.cad_defects) {
    const int n = static_cast<int>(m.vertices.size());
    // Fin on edge 0-1 (bottom, y = -h): its apex inside the box, on the bottom plane.
    m.vertices.push_back(link.centre + Vec3(0.0, -0.5 * h.y(), -h.z()));
    m.triangles.emplace_back(0, 1, n);
    // Bow tie at corner 7 (top, +x +y): two small triangles on the top face sharing only it.
    m.vertices.push_back(link.centre + Vec3(0.5 * h.x(), 0.8 * h.y(), h.z()));
    m.vertices.push_back(link.centre + Vec3(0.8 * h.x(), 0.5 * h.y(), h.z()));
    m.vertices.push_back(link.centre + Vec3(0.5 * h.x(), 0.5 * h.y(), h.z()));
    m.triangles.emplace_back(7, n + 1, n + 3);
    m.triangles.emplace_back(7, n + 3, n + 2);
  }
  return m;
}

std::string vec_text(const Vec3& v) {
  std::ostringstream out;
  out.precision(10);
  out << v.x() << ' ' << v.y() << ' ' << v.z();
  return out.str();
}

std::string robot_mjcf(const std::vector<Link>& links) {
  std::ostringstream x;
  x.precision(10);
  x << "<mujoco model=\"motionopt_robot\">\n"
       "  <!-- motionopt's example robot: one hinge per body, link meshes used twice -->\n"
       "  <compiler angle=\"radian\" meshdir=\"meshes\" autolimits=\"true\" "
       "inertiafromgeom=\"false\"/>\n"
       "  <option timestep=\"0.002\"/>\n"
       "  <default>\n"
       "    <joint damping=\"0.5\" armature=\"0.01\"/>\n"
       "    <default class=\"visual\">\n"
       "      <geom type=\"mesh\" contype=\"0\" conaffinity=\"0\" group=\"1\" density=\"0\"/>\n"
       "    </default>\n"
       "    <default class=\"collision\">\n"
       "      <geom type=\"mesh\" group=\"3\"/>\n"
       "    </default>\n"
       "  </default>\n"
       "  <custom>\n"
       "    <text name=\"contact_bodies\" data=\"left_ankle_roll_link right_ankle_roll_link\"/>\n"
       "  </custom>\n"
       "  <asset>\n";
  for (const Link& l : links)
    if (l.half.x() > 0)
      x << "    <mesh name=\"" << l.name << "\" file=\"" << l.name << ".stl\"/>\n";
  x << "  </asset>\n  <worldbody>\n"
       "    <geom name=\"floor\" type=\"plane\" size=\"0 0 0.05\"/>\n"
       "    <light pos=\"0 0 3\"/>\n";
  // Depth-first, children in list order.
  std::function<void(const Link&, int)> body = [&](const Link& l, int depth) {
    const std::string pad(2 * depth, ' ');
    x << pad << "<body name=\"" << l.name << "\" pos=\"" << vec_text(l.pos) << "\">\n";
    x << pad << "  <inertial pos=\"0 0 0\" mass=\"" << (l.parent.empty() ? 5.0 : 1.0)
      << "\" diaginertia=\"0.01 0.01 0.01\"/>\n";
    if (l.parent.empty()) {
      x << pad << "  <freejoint name=\"floating_base\"/>\n";
    } else {
      x << pad << "  <joint name=\"" << l.name.substr(0, l.name.size() - 5) << "_joint\" axis=\""
        << l.axis << "\" range=\"" << l.lower << ' ' << l.upper << "\"/>\n";
    }
    if (l.half.x() > 0) {
      x << pad << "  <geom class=\"visual\" mesh=\"" << l.name << "\" rgba=\"0.7 0.7 0.7 1\"/>\n";
      x << pad << "  <geom class=\"collision\" mesh=\"" << l.name << "\"/>\n";
    }
    if (l.name.find("ankle_roll") != std::string::npos)
      x << pad << "  <site name=\"" << l.name << "_sole\" pos=\"0.03 0 " << -kAnkleHeight
        << "\"/>\n";
    for (const Link& c : links)
      if (c.parent == l.name) body(c, depth + 1);
    x << pad << "</body>\n";
  };
  body(links[0], 2);
  x << "  </worldbody>\n  <actuator>\n";
  for (const Link& l : links)
    if (!l.parent.empty()) {
      const std::string joint = l.name.substr(0, l.name.size() - 5) + "_joint";
      x << "    <motor name=\"" << joint << "_motor\" joint=\"" << joint
        << "\" ctrlrange=\"-100 100\"/>\n";
    }
  x << "  </actuator>\n  <sensor>\n";
  for (const Link& l : links)
    if (!l.parent.empty()) {
      const std::string joint = l.name.substr(0, l.name.size() - 5) + "_joint";
      x << "    <jointpos name=\"" << joint << "_pos\" joint=\"" << joint << "\"/>\n";
    }
  x << "    <framequat name=\"imu_quat\" objtype=\"body\" objname=\"pelvis\"/>\n"
       "  </sensor>\n</mujoco>\n";
  return x.str();
}

// Planar two-link leg IK: hip pitch, knee and ankle pitch that put the ankle `forward` metres
// ahead of the hip and `down` below it with the foot flat (pitch about +y moves a hanging
// leg backwards, so a leg reaching forwards has a negative hip pitch).
Eigen::Vector3d leg_angles(double forward, double down) {
  const double d = std::min(std::hypot(forward, down), kThigh + kShank - 1e-6);
  const double knee =
      kPi - std::acos((kThigh * kThigh + kShank * kShank - d * d) / (2 * kThigh * kShank));
  const double alpha = std::acos((kThigh * kThigh + d * d - kShank * kShank) / (2 * kThigh * d));
  const double hip = -(std::atan2(forward, down) + alpha);
  return Eigen::Vector3d(hip, knee, -(hip + knee));
}

Heightfield robot_ground() {
  Heightfield hf;
  hf.dx = 0.05;
  hf.nx = 100;  // x from -0.5 to 4.45
  hf.ny = 30;   // y from -0.75 to 0.7
  hf.min_point = Eigen::Vector2d(-0.5, -0.75);
  hf.heights.assign(static_cast<size_t>(hf.nx) * hf.ny, 0.0);
  return hf;
}

MotionFrames robot_walk(const Model& model, std::uint64_t seed, bool perturb) {
  const int T = 90;
  const double speed = 0.5, period = 1.0, stance = 0.6;
  const int B = model.num_bodies();
  MotionParams p = MotionParams::zeros(T, model.num_dofs());
  MotionFrames like;
  like.fps = kFps;
  like.contacts.assign(T, std::vector<double>(B, 0.0));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 2 * kPi);
  const double drift_phase = u(rng);
  std::vector<double> jitter_phase(model.num_dofs());
  for (double& j : jitter_phase) j = u(rng);
  auto dof = [&](const std::string& body) {
    return model.body(model.require_body(body)).dof_offset;
  };

  for (int t = 0; t < T; ++t) {
    const double time = t / kFps;
    const double root_x = speed * time;
    double root_z = kPelvisHeight;
    for (const int side : {1, -1}) {
      const std::string s = side > 0 ? "left_" : "right_";
      // Phase of this foot's cycle: stance on [0, stance), swing after; the right foot half a
      // period later. The stance foot stands where the hip is at mid-stance.
      const double shift = side > 0 ? 0.0 : 0.5 * period;
      const double cycle = std::floor((time + shift) / period);
      const double phase = (time + shift) / period - cycle;
      double foot_x, lift = 0.0;
      if (phase < stance) {
        foot_x = speed * ((cycle + 0.5 * stance) * period - shift);
        like.contacts[t][model.require_body(s + "ankle_roll_link")] = 1.0;
      } else {
        const double a = (phase - stance) / (1.0 - stance);  // 0..1 over the swing
        const double from = speed * ((cycle + 0.5 * stance) * period - shift);
        const double to = from + speed * period;
        const double smooth = 0.5 - 0.5 * std::cos(kPi * a);
        foot_x = from + (to - from) * smooth;
        lift = 0.06 * std::sin(kPi * a);
      }
      const Eigen::Vector3d q =
          leg_angles(foot_x - root_x, kPelvisHeight - kHipDrop - (kAnkleHeight + lift));
      p.joint_dof(t, dof(s + "hip_pitch_link")) = q[0];
      p.joint_dof(t, dof(s + "knee_link")) = q[1];
      p.joint_dof(t, dof(s + "ankle_pitch_link")) = q[2];
      // Arms swing against the leg of their side; elbows bent.
      const double swing = 0.35 * std::sin(2 * kPi * (time + shift) / period);
      p.joint_dof(t, dof(s + "shoulder_pitch_link")) = swing;
      p.joint_dof(t, dof(s + "shoulder_roll_link")) = 0.15 * side;
      p.joint_dof(t, dof(s + "elbow_link")) = 0.5;
    }
    p.root_pos.row(t) << root_x, 0.0, root_z;
  }
  if (perturb) {
    for (int t = 0; t < T; ++t) {
      const double time = t / kFps;
      p.root_pos(t, 2) -= 0.06;                                                 // feet 6 cm deep
      p.root_pos(t, 0) += 0.04 * std::sin(2 * kPi * time / 1.3 + drift_phase);  // stance slides
      for (int d = 0; d < model.num_dofs(); ++d)
        p.joint_dof(t, d) += 0.02 * std::sin(2 * kPi * 1.7 * time + jitter_phase[d]);
      // Past two limits: the waist rolls beyond 0.5 in frames 40..55, the right elbow bends
      // beyond 2.1 in frames 20..35.
      if (t >= 40 && t <= 55)
        p.joint_dof(t, dof("waist_roll_link")) = 0.7 * std::sin(kPi * (t - 40) / 15.0);
      if (t >= 20 && t <= 35)
        p.joint_dof(t, dof("right_elbow_link")) = 0.5 + 1.85 * std::sin(kPi * (t - 20) / 15.0);
    }
  }
  MotionFrames motion = motion_from_params(model, p, like);
  motion.contacts = like.contacts;
  return motion;
}

const char* kRobotConfig =
    R"(# motionopt robot example: the sunk, sliding walk of a hinge-joint robot with
# CAD link meshes, on a flat heightfield.
# motionopt optimize --config robot.yaml --motion robot_walk.pkl --out robot_walk_opt.pkl
char_model: robot.xml
num_iters: 800
step_size: 0.002
w_joint_limits: 100000.0
auto_compute_body_constraints: true
body_constraint_sole_radius: 0.002
char_point_samples:
  geoms: collision
  mesh_points_per_m2: 2000
terrain:
  backend: heightfield
exp_name: robot
seed: 1
)";

const char* kRobotMeshConfig =
    R"(# motionopt robot example on the same ground as a mesh (embree backend).
# motionopt optimize --config robot_mesh.yaml --motion robot_walk.pkl --out robot_walk_mesh_opt.pkl
char_model: robot.xml
num_iters: 800
step_size: 0.002
w_joint_limits: 100000.0
auto_compute_body_constraints: true
body_constraint_sole_radius: 0.002
char_point_samples:
  geoms: collision
  mesh_points_per_m2: 2000
terrain:
  file: robot_ground.obj
  backend: embree
exp_name: robot_mesh
seed: 1
)";

}  // namespace

RobotExampleOutputs generate_robot_example(const std::string& folder, std::uint64_t seed) {
  RobotExampleOutputs out;
  out.folder = folder;
  const fs::path dir(folder);
  fs::create_directories(dir / "meshes");
  auto path = [&](const std::string& name) {
    const std::string p = (dir / name).string();
    out.files.push_back(p);
    return p;
  };
  const std::vector<Link> links = robot_links();
  for (const Link& l : links)
    if (l.half.x() > 0) save_binary_stl(link_mesh(l), path("meshes/" + l.name + ".stl"));
  out.character = path("robot.xml");
  write_file_atomically(out.character, robot_mjcf(links));
  const Model model = load_mjcf(out.character);

  const Heightfield ground = robot_ground();
  auto write_walk = [&](const std::string& file, bool perturb) {
    MotionFile motion_file;
    motion_file.motion = robot_walk(model, seed, perturb);
    motion_file.terrain = ground;
    write_motion_file(file, motion_file, model, MotionFileFormat::kParcMs);
  };
  out.motion = path("robot_walk.pkl");
  write_walk(out.motion, true);
  out.clean_motion = path("robot_walk_clean.pkl");
  write_walk(out.clean_motion, false);
  out.mesh_terrain = path("robot_ground.obj");
  save_mesh(heightfield_to_mesh(ground, 1.0), out.mesh_terrain);
  out.config = path("robot.yaml");
  write_file_atomically(out.config, kRobotConfig);
  out.mesh_config = path("robot_mesh.yaml");
  write_file_atomically(out.mesh_config, kRobotMeshConfig);
  return out;
}

}  // namespace motionopt
