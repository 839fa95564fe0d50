// motionopt optimize end to end: on the bundled example and on a PARC case, with few
// iterations; the summary's terms equal what eval says of the written motion.
#include <gtest/gtest.h>

#include "cli_runner.h"

namespace motionopt {
namespace {
using namespace motionopt::testing;
namespace fs = std::filesystem;

fs::path make_example(const fs::path& dir) {
  const CliResult r = run_cli({"example", "--out-dir", (dir / "ex").string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return dir / "ex";
}

TEST(OptimizeCommandTest, ExampleLosesItsPenetrationAndEvalAgrees) {
  const fs::path dir = test_dir();
  const fs::path ex = make_example(dir);
  const std::string out = (dir / "walk_opt.json").string();
  const CliResult r = run_cli({"optimize", "--config", (ex / "example.yaml").string(), "--motion",
                               (ex / "walk_stairs.pkl").string(), "--out", out, "--summary",
                               (dir / "summary.json").string(), "--set", "num_iters=80", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s = read_json(dir / "summary.json");
  EXPECT_EQ(s["iterations"], 80);
  EXPECT_EQ(s["backend"], "heightfield");
  EXPECT_GT(s["threads"].get<int>(), 0);
  EXPECT_GT(s["seconds_per_iter"].get<double>(), 0.0);
  EXPECT_EQ(s["body_constraints"]["source"], "auto_compute_body_constraints");
  // The perturbed walk is sunk 2.5-4.5 cm into the ground: PENETRATION ~ 160.
  EXPECT_GT(s["before"]["PENETRATION_LOSS"].get<double>(), 50.0);
  EXPECT_LT(s["after"]["PENETRATION_LOSS"].get<double>(), 1.0);
  EXPECT_LT(s["after"]["TOTAL"].get<double>(), 0.1 * s["before"]["TOTAL"].get<double>());
  EXPECT_GT(s["metrics_before"]["max_penetration_m"].get<double>(), 0.02);
  EXPECT_LT(s["metrics_after"]["max_penetration_m"].get<double>(), 0.01);

  // eval of the written result against the input gives the optimizer's own "after".
  // (example.yaml recomputes the body constraints from the source, as optimize did.)
  const CliResult e = run_cli({"eval", "--config", (ex / "example.yaml").string(), "--char",
                               (ex / "humanoid_example.xml").string(), "--motion", out,
                               "--source", (ex / "walk_stairs.pkl").string()});
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const nlohmann::json losses = nlohmann::json::parse(e.out);
  for (const auto& [name, value] : s["after"].items())
    expect_close(losses[name].get<double>(), value.get<double>(), 1e-3, 1e-3, name);
}

TEST(OptimizeCommandTest, ParcCaseImprovesAndWritesEveryTerm) {
  const fs::path dir = test_dir();
  const std::string c = shared("parc/cases/teaser/");
  const CliResult r = run_cli(
      {"optimize", "--config", std::string(MOTIONOPT_SOURCE_DIR) + "/experiments/configs/parc_cases.yaml",
       "--char", shared("parc/humanoid.xml"), "--motion", c + "input.pkl", "--out",
       (dir / "out.pkl").string(), "--summary", (dir / "s.json").string(), "--set",
       "num_iters=30", "--set", "body_points_file=" + c + "body_points.json", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s = read_json(dir / "s.json");
  const nlohmann::json ref = read_json(c + "reference.json");
  for (const auto& [name, value] : ref["losses_src"].items()) {
    ASSERT_TRUE(s["before"].contains(name)) << name;
    expect_close(s["before"][name].get<double>(), value.get<double>(), 2e-4, 1e-6, name);
    ASSERT_TRUE(s["after"].contains(name)) << name;
  }
  EXPECT_EQ(s["body_constraints"]["source"], "input misc_data");
  EXPECT_EQ(s["points_per_frame"], ref["points_per_frame"]);
  EXPECT_LT(s["after"]["PENETRATION_LOSS"].get<double>(),
            0.5 * s["before"]["PENETRATION_LOSS"].get<double>());
  EXPECT_LT(s["after"]["TOTAL"].get<double>(), s["before"]["TOTAL"].get<double>());
}

TEST(OptimizeCommandTest, MeshTerrainWithOverhangOnTheVdbBackend) {
  const fs::path dir = test_dir();
  const fs::path ex = make_example(dir);
  auto run = [&](const std::string& config, const std::string& name, int iters) {
    const CliResult r = run_cli({"optimize", "--config", (ex / config).string(), "--motion",
                                 (ex / "walk_stairs.pkl").string(), "--out",
                                 (dir / (name + ".pkl")).string(), "--summary",
                                 (dir / (name + ".json")).string(), "--set",
                                 "num_iters=" + std::to_string(iters), "--set",
                                 "terrain.voxel_size=0.04", "-q"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return read_json(dir / (name + ".json"));
  };
  const nlohmann::json ground = run("example.yaml", "ground", 0);
  const nlohmann::json roof = run("example_overhang.yaml", "roof", 30);
  EXPECT_EQ(roof["backend"], "vdb");
  // The barely ducking head goes into the roof slab, which the heightfield does not have.
  EXPECT_GT(roof["before"]["PENETRATION_LOSS"].get<double>(),
            ground["before"]["PENETRATION_LOSS"].get<double>() + 1.0);
  EXPECT_LT(roof["after"]["PENETRATION_LOSS"].get<double>(),
            0.1 * roof["before"]["PENETRATION_LOSS"].get<double>());
}

TEST(OptimizeCommandTest, WritesMimicKitWhenAsked) {
  const fs::path dir = test_dir();
  const fs::path ex = make_example(dir);
  const std::string character = (ex / "humanoid_example.xml").string();
  const CliResult r = run_cli({"optimize", "--config", (ex / "example.yaml").string(), "--motion",
                               (ex / "walk_stairs.pkl").string(), "--out",
                               (dir / "mk.pkl").string(), "--format", "mimickit", "--set",
                               "num_iters=3", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // MimicKit files hold no terrain: eval needs it from the source.
  const CliResult e = run_cli({"eval", "--char", character, "--motion", (dir / "mk.pkl").string(),
                               "--source", (ex / "walk_stairs.pkl").string()});
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_GT(nlohmann::json::parse(e.out)["ROOT_POS_LOSS"].get<double>(), 0.0);
}

TEST(OptimizeCommandTest, FrameStrideSubsamplesLikeParc) {
  const fs::path dir = test_dir();
  const fs::path ex = make_example(dir);
  const CliResult r = run_cli({"optimize", "--config", (ex / "example.yaml").string(), "--motion",
                               (ex / "walk_stairs.pkl").string(), "--out",
                               (dir / "o.json").string(), "--summary", (dir / "s.json").string(),
                               "--set", "num_iters=2", "--set", "frame_stride=4", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s = read_json(dir / "s.json");
  EXPECT_EQ(s["frames"], (195 + 3) / 4);
  const nlohmann::json out = read_json(dir / "o.json");
  EXPECT_EQ(out["motion_data"]["fps"].get<double>(), 7.0);  // PARC: 30 // 4
  EXPECT_EQ(out["motion_data"]["root_pos"].size(), 49u);
}

TEST(OptimizeCommandTest, RefusesToOverwriteItsInput) {
  const fs::path dir = test_dir();
  const fs::path ex = make_example(dir);
  const std::string in = (ex / "walk_stairs.pkl").string();
  const std::string before = read_all(in);
  const CliResult r = run_cli({"optimize", "--config", (ex / "example.yaml").string(), "--motion",
                               in, "--out", in, "--set", "num_iters=1", "-q"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(read_all(in), before);
}

TEST(OptimizeCommandTest, SimplifyKeepsCloseAndLowersJerk) {
  const fs::path dir = test_dir();
  const fs::path ex = make_example(dir);
  const CliResult r = run_cli({"simplify", "--config", (ex / "example.yaml").string(), "--motion",
                               (ex / "walk_stairs.pkl").string(), "--out",
                               (dir / "simple.pkl").string(), "--summary",
                               (dir / "s.json").string(), "--set", "num_iters=20", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s = read_json(dir / "s.json");
  EXPECT_EQ(s["backend"], "none");
  EXPECT_TRUE(s["before"].contains("JERK_SIMPLE_LOSS"));
  EXPECT_LT(s["after"]["TOTAL"].get<double>(), s["before"]["TOTAL"].get<double>());
}

}  // namespace
}  // namespace motionopt
