#include "experiments/app/example_scene.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "geometry/heightfield_mesh.h"
#include "kinematics/rotation.h"

namespace motionopt {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kFps = 30.0;

// Stairs: three steps of 0.12 m rise and 0.4 m tread from x = 1.5; the top one continues
// as the platform.
constexpr double kStairStartX = 1.5;
constexpr double kTread = 0.4;
constexpr double kRise = 0.12;
constexpr int kSteps = 3;

// The example humanoid's leg (see example/humanoid_example.xml).
constexpr double kHipOffsetZ = -0.04;  // thigh body in the pelvis frame
constexpr double kHipOffsetY = 0.09;
constexpr double kThigh = 0.42;       // hip -> knee
constexpr double kShin = 0.41;        // knee -> ankle
constexpr double kAnkleAboveSole = 0.05;

double smoothstep(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * (3.0 - 2.0 * s);
}

// 1 on [b, c], smooth ramps over [a, b] and [c, d], 0 outside.
double plateau(double x, double a, double b, double c, double d) {
  return smoothstep((x - a) / (b - a)) * (1.0 - smoothstep((x - c) / (d - c)));
}

Quat about_y(double angle) { return quat_from_axis_angle(Vec3::UnitY(), angle); }

void append_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, TriangleMesh& mesh) {
  const int base = static_cast<int>(mesh.vertices.size());
  for (int k = 0; k < 8; ++k)
    mesh.vertices.emplace_back(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(),
                               k & 4 ? hi.z() : lo.z());
  // Two counter-clockwise (seen from outside) triangles per face.
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    mesh.triangles.emplace_back(base + f[0], base + f[1], base + f[2]);
    mesh.triangles.emplace_back(base + f[0], base + f[2], base + f[3]);
  }
}

// One foot's plan: where it stands (ankle x) and when it moves.
struct Footstep {
  double land_time;
  double ankle_x;
};

struct FootState {
  Vec3 ankle;
  bool in_contact;
};

FootState foot_at(const std::vector<Footstep>& steps, double y, double t) {
  constexpr double kSwing = 0.4;
  double x = 0.0;  // both feet start side by side at the origin
  for (const Footstep& s : steps) {
    if (t >= s.land_time) {
      x = s.ankle_x;
      continue;
    }
    const double phase = (t - (s.land_time - kSwing)) / kSwing;
    if (phase <= 0.0) break;
    const double z0 = example_ground_height(x), z1 = example_ground_height(s.ankle_x);
    const double ease = smoothstep(phase);
    const double lift = (0.07 + 0.5 * std::abs(z1 - z0)) * std::sin(kPi * phase);
    return {Vec3(x + (s.ankle_x - x) * ease, y,
                 z0 + (z1 - z0) * ease + lift + kAnkleAboveSole),
            false};
  }
  return {Vec3(x, y, example_ground_height(x) + kAnkleAboveSole), true};
}

// Planar two-link leg: hip pitch and knee flexion that put the ankle at `ankle` (same y as
// the hip). Hip pitch about +y: negative swings the leg forward; knee >= 0 flexes.
void leg_ik(const Vec3& hip, const Vec3& ankle, double& hip_pitch, double& knee) {
  const double dx = ankle.x() - hip.x(), dz = ankle.z() - hip.z();
  const double reach = std::min(std::hypot(dx, dz), 0.999 * (kThigh + kShin));
  const double toward = std::atan2(-dx, -dz);  // pitch of the hip->ankle line
  const double cos_knee =
      (kThigh * kThigh + kShin * kShin - reach * reach) / (2.0 * kThigh * kShin);
  knee = kPi - std::acos(std::clamp(cos_knee, -1.0, 1.0));
  const double cos_hip = (kThigh * kThigh + reach * reach - kShin * kShin) / (2.0 * kThigh * reach);
  hip_pitch = toward - std::acos(std::clamp(cos_hip, -1.0, 1.0));
}

// Highest hip above an ankle that the leg reaches with the knee slightly bent.
double max_hip_height(const Vec3& ankle, double hip_x) {
  const double reach = 0.97 * (kThigh + kShin);
  const double dx = ankle.x() - hip_x;
  return ankle.z() + std::sqrt(std::max(reach * reach - dx * dx, 0.0));
}

// Deterministic uniform in [0, 1): our own mapping, identical on every platform.
double uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

double example_ground_height(double x) {
  if (x < kStairStartX) return 0.0;
  const int step = std::min(kSteps, 1 + static_cast<int>((x - kStairStartX) / kTread));
  return step * kRise;
}

Heightfield example_heightfield() {
  Heightfield hf;
  hf.dx = 0.05;
  hf.nx = 141;  // x from -1.0 to 6.05
  hf.ny = 61;   // y from -1.5 to 1.55
  hf.min_point = Eigen::Vector2d(-1.0 + 0.5 * hf.dx, -1.5 + 0.5 * hf.dx);
  hf.heights.resize(static_cast<size_t>(hf.nx) * hf.ny);
  for (int i = 0; i < hf.nx; ++i)
    for (int j = 0; j < hf.ny; ++j)
      hf.height(i, j) = example_ground_height(hf.min_point.x() + i * hf.dx);
  return hf;
}

TriangleMesh example_overhang_mesh(const Heightfield& ground) {
  TriangleMesh mesh = heightfield_to_mesh(ground, 0.5);
  const double platform = kSteps * kRise;
  append_box(Eigen::Vector3d(kExampleOverhangStartX, -1.0, platform + kExampleOverhangClearance),
             Eigen::Vector3d(kExampleOverhangEndX, 1.0, platform + kExampleOverhangClearance + 0.2),
             mesh);
  mesh.source = "motionopt example: stairs, platform and roof slab";
  return mesh;
}

MotionFrames example_walk_motion(const Model& model, const ExampleMotionOptions& options) {
  // Right foot first; stairs get one foot per tread; the last step closes the stance.
  const double right_x[] = {0.30, 1.32, 2.00, 2.90, 3.90, 4.90};
  const double left_x[] = {0.85, 1.60, 2.40, 3.40, 4.40, 4.90};
  std::vector<Footstep> right, left;
  for (int k = 0; k < 6; ++k) {
    right.push_back({0.6 + 1.0 * k, right_x[k]});
    left.push_back({1.1 + 1.0 * k, left_x[k]});
  }
  left.back().land_time = right.back().land_time + 0.45;
  const double duration = left.back().land_time + 0.4;
  const int frames = static_cast<int>(std::round(duration * kFps)) + 1;

  std::mt19937_64 rng(options.seed);
  auto phase = [&rng]() { return 2.0 * kPi * uniform(rng); };
  const double drift_phase = phase(), sink_phase = phase();
  const int B = model.num_bodies();
  // Smooth per-dof jitter: two sinusoids per joint axis with random phases.
  std::vector<Eigen::Vector4d> jitter(static_cast<size_t>(B) * 3);
  for (auto& j : jitter) j = Eigen::Vector4d(phase(), phase(), 0.5 + 1.5 * uniform(rng), 0.0);

  const int torso = model.require_body("torso"), head = model.require_body("head");
  const int r_thigh = model.require_body("right_thigh"), l_thigh = model.require_body("left_thigh");
  const int r_shin = model.require_body("right_shin"), l_shin = model.require_body("left_shin");
  const int r_foot = model.require_body("right_foot"), l_foot = model.require_body("left_foot");
  const int r_arm = model.require_body("right_upper_arm"),
            l_arm = model.require_body("left_upper_arm");
  const int r_elbow = model.require_body("right_lower_arm"),
            l_elbow = model.require_body("left_lower_arm");

  // Feet first, then the root height they allow, smoothed, then the legs by IK.
  // Ducking under the roof: knees dip and the torso leans forward; the perturbed walk
  // barely ducks, so its head goes into the roof slab.
  const double dip = options.perturb ? 0.05 : 0.12;
  const double lean_amount = options.perturb ? 0.15 : 0.7;  // radians
  std::vector<FootState> feet_r(frames), feet_l(frames);
  std::vector<double> root_x(frames), root_z(frames), duck(frames);
  for (int t = 0; t < frames; ++t) {
    const double time = t / kFps;
    feet_r[t] = foot_at(right, -kHipOffsetY, time);
    feet_l[t] = foot_at(left, kHipOffsetY, time);
    root_x[t] = 0.5 * (feet_r[t].ankle.x() + feet_l[t].ankle.x()) + 0.06;
    duck[t] = plateau(root_x[t], kExampleOverhangStartX - 0.5, kExampleOverhangStartX - 0.1,
                      kExampleOverhangEndX, kExampleOverhangEndX + 0.4);
    const double hip_x = root_x[t];
    const double reach_limit = std::min(max_hip_height(feet_r[t].ankle, hip_x),
                                        max_hip_height(feet_l[t].ankle, hip_x));
    root_z[t] = reach_limit - 0.02 - dip * duck[t] - kHipOffsetZ;
  }
  std::vector<double> smooth_z(root_z);
  for (int t = 0; t < frames; ++t) {
    double sum = 0.0;
    int n = 0;
    for (int k = std::max(0, t - 3); k <= std::min(frames - 1, t + 3); ++k, ++n) sum += root_z[k];
    smooth_z[t] = std::min(sum / n, root_z[t] + 0.02);  // never beyond what the legs reach
  }

  MotionFrames motion;
  motion.fps = kFps;
  motion.loop_mode = LoopMode::kClamp;
  motion.root_pos.resize(frames);
  motion.root_rot.assign(frames, Quat::Identity());
  motion.joint_rot.assign(frames, std::vector<Quat>(B - 1, Quat::Identity()));
  motion.contacts.assign(frames, std::vector<double>(B, 0.0));

  for (int t = 0; t < frames; ++t) {
    const double time = t / kFps;
    Vec3 root(root_x[t], 0.0, smooth_z[t]);
    const Vec3 hip_r = root + Vec3(0, -kHipOffsetY, kHipOffsetZ);
    const Vec3 hip_l = root + Vec3(0, kHipOffsetY, kHipOffsetZ);
    double pitch_r, knee_r, pitch_l, knee_l;
    leg_ik(hip_r, feet_r[t].ankle, pitch_r, knee_r);
    leg_ik(hip_l, feet_l[t].ankle, pitch_l, knee_l);
    auto set = [&](int body, const Quat& q) { motion.joint_rot[t][body - 1] = q; };
    set(r_thigh, about_y(pitch_r));
    set(l_thigh, about_y(pitch_l));
    set(r_shin, hinge_rotation(Vec3::UnitY(), knee_r));
    set(l_shin, hinge_rotation(Vec3::UnitY(), knee_l));
    set(r_foot, about_y(-(pitch_r + knee_r)));  // sole parallel to the ground
    set(l_foot, about_y(-(pitch_l + knee_l)));
    const double lean = lean_amount * duck[t];
    set(torso, about_y(0.05 + lean));
    set(head, about_y(-0.6 * lean));
    // Arms swing against the legs of the other side.
    const double swing_r = 0.8 * pitch_l, swing_l = 0.8 * pitch_r;
    set(r_arm, about_y(swing_r) * quat_from_axis_angle(Vec3::UnitX(), 0.08));
    set(l_arm, about_y(swing_l) * quat_from_axis_angle(Vec3::UnitX(), -0.08));
    set(r_elbow, hinge_rotation(Vec3::UnitY(), -0.3 + 0.4 * std::min(swing_r, 0.0)));
    set(l_elbow, hinge_rotation(Vec3::UnitY(), -0.3 + 0.4 * std::min(swing_l, 0.0)));
    motion.contacts[t][r_foot] = feet_r[t].in_contact ? 1.0 : 0.0;
    motion.contacts[t][l_foot] = feet_l[t].in_contact ? 1.0 : 0.0;

    if (options.perturb) {
      // Sunk into the ground by 2.5 to 4.5 cm and drifting back and forth along x.
      root.z() -= 0.035 + 0.01 * std::sin(2.0 * kPi * time / 1.7 + sink_phase);
      root.x() += 0.03 * std::sin(2.0 * kPi * time / 2.3 + drift_phase);
      // A wobbling root rotation (an exactly identity root could never move under PARC's
      // exp-map cut-off, whose gradient is zero there).
      motion.root_rot[t] = quat_from_exp_map(
          Vec3(0.02 * std::sin(2.0 * kPi * time / 1.3 + drift_phase),
               0.02 * std::sin(2.0 * kPi * time / 1.1 + sink_phase), 0.01));
      for (int b = 1; b < B; ++b) {
        Vec3 omega;
        for (int a = 0; a < 3; ++a) {
          const Eigen::Vector4d& j = jitter[b * 3 + a];
          omega[a] = 0.02 * (std::sin(j[2] * 2.0 * kPi * time + j[0]) +
                             std::sin(1.7 * j[2] * 2.0 * kPi * time + j[1]));
        }
        const Body& body = model.body(b);
        if (body.num_dofs == 1) omega = body.hinge_axis * omega.dot(body.hinge_axis);
        if (body.num_dofs == 0) continue;
        motion.joint_rot[t][b - 1] = motion.joint_rot[t][b - 1] * quat_from_exp_map(omega);
      }
    }
    motion.root_pos[t] = root;
  }
  return motion;
}

}  // namespace motionopt
