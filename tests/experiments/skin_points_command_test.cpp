// char_point_samples.skin through the command line: `motionopt points` samples a skinned
// glTF figure (written by our own code) instead of the MJCF geoms.
#include <gtest/gtest.h>

#include <fstream>

#include "cli_runner.h"
#include "kinematics/forward_kinematics.h"
#include "kinematics/mjcf_loader.h"
#include "kinematics/motion.h"
#include "tests/common/skinned_gltf.h"

namespace motionopt {
namespace {

const char* kFigure = R"(<mujoco model="figure">
  <worldbody>
    <body name="pelvis">
      <freejoint/>
      <geom type="sphere" size="0.1"/>
      <body name="left_leg" pos="0 0.1 -0.1"><joint axis="0 1 0"/><geom type="sphere" size="0.05"/></body>
      <body name="torso" pos="0 0 0.2">
        <joint axis="1 0 0"/><joint axis="0 1 0"/><joint axis="0 0 1"/>
        <geom type="sphere" size="0.1"/>
      </body>
    </body>
  </worldbody>
</mujoco>
)";

TEST(SkinPointsCommand, PointsFollowTheSkinAndAnUnmatchedJointIsAnError) {
  const std::filesystem::path dir = testing::test_dir();
  const std::string mjcf = (dir / "figure.xml").string();
  std::ofstream(mjcf) << kFigure;
  const Model model = load_mjcf(mjcf);
  BodyStates zero;
  forward_kinematics(model, MotionParams::zeros(1, model.num_dofs()), zero);
  const std::vector<testing::Box> boxes = {
      {Vec3(0, 0, 0), Vec3(0.1, 0.15, 0.08), 0},
      {zero.position(0, 1) + Vec3(0, 0, -0.2), Vec3(0.05, 0.05, 0.2), 1},
      {zero.position(0, 2) + Vec3(0, 0, 0.15), Vec3(0.12, 0.15, 0.15), 2}};
  testing::write_skin((dir / "figure.gltf").string(), boxes, {"pelvis", "LeftLeg", "torso"});
  std::ofstream(dir / "cfg.yaml")
      << "char_point_samples:\n  skin: figure.gltf\n"
         "  skin_num_points: 300\n  skin_body_map: {LeftLeg: left_leg}\n";
  const std::string out = (dir / "points.json").string();
  testing::CliResult r = testing::run_cli(
      {"points", "--config", (dir / "cfg.yaml").string(), "--char", mjcf, "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json points = nlohmann::json::parse(testing::read_all(out));
  ASSERT_EQ(points.size(), 3u);
  size_t total = 0;
  for (const auto& body : points) {
    EXPECT_GT(body.size(), 10u);  // every body has skin points, not its one sphere's
    total += body.size();
  }
  EXPECT_EQ(total, 300u);
  // The leg's points lie on its box, in the leg's frame (its box spans z -0.4 .. 0 there).
  for (const auto& p : points[1]) {
    EXPECT_LE(p[2].get<double>(), 1e-6);
    EXPECT_GE(p[2].get<double>(), -0.4 - 1e-6);
  }

  // Without the map the skin's LeftLeg names no body: one error naming the file and joint.
  std::ofstream(dir / "cfg.yaml", std::ios::trunc) << "char_point_samples:\n  skin: figure.gltf\n";
  r = testing::run_cli(
      {"points", "--config", (dir / "cfg.yaml").string(), "--char", mjcf, "--out", out});
  EXPECT_NE(r.exit_code, 0);
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_NE(r.err.find("figure.gltf"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'LeftLeg'"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace motionopt
