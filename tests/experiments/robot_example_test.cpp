// The robot example end to end (issue 12's checks): collision geoms only, every face of the
// CAD meshes used, nothing on stderr, sole constraints on the mesh feet that hold in stance,
// and no hinge past its range after the optimization.
#include "experiments/app/robot_example.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "cli_runner.h"
#include "experiments/app/clip_input.h"
#include "experiments/app/config.h"
#include "geometry/character_points.h"
#include "geometry/mesh_soup.h"
#include "geometry/terrain.h"
#include "kinematics/forward_kinematics.h"
#include "kinematics/mjcf_loader.h"
#include "optim/approx_body_constraints.h"
#include "optim/joint_limit_term.h"

namespace motionopt {
namespace {

TEST(RobotExample, HingeRobotWithCadMeshesAndADefectiveWalk) {
  const std::filesystem::path dir = testing::test_dir();
  const RobotExampleOutputs robot = generate_robot_example(dir.string(), 1);
  const Model model = load_mjcf(robot.character);
  EXPECT_GE(model.num_bodies(), 20);
  EXPECT_LE(model.num_bodies(), 30);
  int hinges = 0, meshes = 0;
  for (const Body& b : model.bodies()) {
    if (b.joint == JointType::kHinge) {
      ++hinges;
      EXPECT_EQ(b.limits.lower.size(), 1u) << b.name;
    }
    for (const Geom& g : b.geoms) meshes += g.type == GeomType::kMesh;
  }
  EXPECT_EQ(hinges, model.num_bodies() - 1);
  // The clean walk keeps every hinge in range; the example's walk goes past two.
  const MotionFrames clean = load_motion(robot.clean_motion, model).motion;
  EXPECT_EQ(joint_limit_violations(model, params_from_motion(model, clean)).dof_frames, 0);
  const JointLimitViolations bad = joint_limit_violations(
      model, params_from_motion(model, load_motion(robot.motion, model).motion));
  EXPECT_GT(bad.worst_rad, 0.1);

  // Points from the collision geoms only (half the mesh geoms), every face of the files used.
  const Config config = load_config(robot.config);
  BodyPointSamplingReport report;
  sample_body_points(model, config.char_point_samples, &report);
  EXPECT_EQ(report.geoms_sampled, meshes / 2);
  EXPECT_EQ(report.geoms_skipped, meshes / 2);
  int64_t faces_in_files = 0;
  for (const Body& b : model.bodies())
    for (const Geom& g : b.geoms)
      if (g.collides()) faces_in_files += (std::filesystem::file_size(g.mesh_file) - 84) / 50;
  EXPECT_EQ(report.mesh_faces.faces_in_file, faces_in_files);
  EXPECT_EQ(report.mesh_faces.kept(), faces_in_files);
  EXPECT_EQ(report.summary(), "");
}

TEST(RobotExample, OptimizeQuietlyHoldsSolesAndJointLimits) {
  const std::filesystem::path dir = testing::test_dir();
  const RobotExampleOutputs robot = generate_robot_example(dir.string(), 1);
  const std::string out = (dir / "robot_walk_opt.pkl").string();
  const std::string summary_path = (dir / "summary.json").string();
  const testing::CliResult r =
      testing::run_cli({"optimize", "--config", robot.config, "--motion", robot.motion, "--out",
                        out, "--summary", summary_path, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");  // no library chatter, no note: the meshes have nothing to report
  const nlohmann::json s = nlohmann::json::parse(testing::read_all(summary_path));

  // Constraints on both mesh feet, by the sole rule; none dropped.
  const nlohmann::json& bc = s["body_constraints"];
  EXPECT_GT(bc["count"].get<int>(), 2);
  for (const char* foot : {"left_ankle_roll_link", "right_ankle_roll_link"}) {
    ASSERT_TRUE(bc["by_body"].contains(foot)) << bc.dump();
    EXPECT_EQ(bc["by_body"][foot]["rule"], "sole");
  }
  EXPECT_TRUE(bc["no_rule"].empty()) << bc.dump();
  // Joint limits reported whatever the weight; with it on, nothing past a range by 0.01 rad.
  EXPECT_GT(s["joint_limits"]["before"]["worst_rad"].get<double>(), 0.1);
  EXPECT_LE(s["joint_limits"]["after"]["worst_rad"].get<double>(), 0.01);
  EXPECT_LT(s["metrics_after"]["max_penetration_m"].get<double>(),
            0.25 * s["metrics_before"]["max_penetration_m"].get<double>());

  // Sole points hold in stance: each drifts at most 1 cm over its stance phase.
  const Model model = load_mjcf(robot.character);
  const Config config = load_config(robot.config);
  const BodyPoints points = sample_body_points(model, config.char_point_samples);
  const MotionFile input = load_motion(robot.motion, model);
  const Terrain terrain = terrain_from_heightfield(*input.terrain);
  ApproxBodyConstraintOptions options;
  options.body_points = &points;
  options.sole_radius = config.body_constraint_sole_radius;
  const BodyConstraints constraints =
      compute_approx_body_constraints(input.motion, model, terrain, options);
  BodyStates states;
  forward_kinematics(model, load_motion(out, model).motion, states);
  double worst_drift = 0.0;
  int checked = 0;
  for (int b = 0; b < model.num_bodies(); ++b)
    for (const BodyConstraint& c : constraints[b]) {
      double drift = 0.0, off_target = 0.0;
      for (size_t k = 0; k < c.sole_points.size(); ++k) {
        const int i = c.sole_points[k];
        auto world = [&](int t) {
          return Vec3(states.rotation(t, b) * points[b][i] + states.position(t, b));
        };
        for (int t = c.start_frame; t <= c.end_frame; ++t) {
          drift = std::max(drift, (world(t) - world(c.start_frame)).norm());
          off_target = std::max(off_target, (world(t) - c.sole_targets[k]).norm());
        }
        ++checked;
      }
      std::cout << "  " << model.body(b).name << " frames " << c.start_frame << ".." << c.end_frame
                << ": " << c.sole_points.size() << " sole points, worst drift " << drift
                << " m, worst distance to its target " << off_target << " m\n";
      worst_drift = std::max(worst_drift, drift);
    }
  std::cout << "  " << checked << " sole points, worst drift over a stance " << worst_drift
            << " m\n";
  EXPECT_GT(checked, 0);
  EXPECT_LE(worst_drift, 0.01);
}

}  // namespace
}  // namespace motionopt
