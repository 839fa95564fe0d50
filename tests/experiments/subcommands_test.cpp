// fk, points, constraints, sdf and convert end to end on both of PARC's cases.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "cli_runner.h"

namespace motionopt {
namespace {
using namespace motionopt::testing;
namespace fs = std::filesystem;


double max_abs_diff(const nlohmann::json& a, const nlohmann::json& b) {
  if (a.is_number()) return std::abs(a.get<double>() - b.get<double>());
  EXPECT_EQ(a.size(), b.size());
  double m = 0.0;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) m = std::max(m, max_abs_diff(a[i], b[i]));
  return m;
}

class SubcommandsOnCase : public ::testing::TestWithParam<std::string> {};

TEST_P(SubcommandsOnCase, FkMatchesParc) {
  const std::string kCase = "parc/cases/" + GetParam() + "/";
  const fs::path dir = test_dir();
  const CliResult r = run_cli({"fk", "--char", shared("parc/humanoid.xml"), "--motion",
                               shared(kCase + "input.pkl"), "--out", (dir / "fk.json").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json fk = read_json(dir / "fk.json");
  const nlohmann::json ref = read_json(shared(kCase + "reference.json"));
  EXPECT_EQ(fk["body_names"], ref["body_names"]);
  EXPECT_LT(max_abs_diff(fk["body_pos"], ref["fk"]["body_pos"]), 1e-4);
}

TEST_P(SubcommandsOnCase, PointsWithParcDefaultsMatchParc) {
  const std::string kCase = "parc/cases/" + GetParam() + "/";
  const fs::path dir = test_dir();
  const CliResult r = run_cli({"points", "--char", shared("parc/humanoid.xml"), "--config",
                               std::string(MOTIONOPT_SOURCE_DIR) + "/experiments/configs/parc_cases.yaml",
                               "--set", "char_point_samples.parc_capsule_orientation=true",
                               "--out", (dir / "p.json").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json ours = read_json(dir / "p.json");
  const nlohmann::json parc = read_json(shared(kCase + "body_points.json"));
  ASSERT_EQ(ours.size(), parc.size());
  for (size_t b = 0; b < ours.size(); ++b) EXPECT_EQ(ours[b].size(), parc[b].size()) << b;
  EXPECT_LT(max_abs_diff(ours, parc), 1e-5);
}

// Both projections find PARC's frame runs. "parc" (PARC's SGD on the columns) puts the
// points within 1 cm of PARC's; "closest" puts them exactly on the terrain surface, where
// PARC's can sit inside the solid (sfu: a left-foot point 0.047 m deep on a column face).
TEST_P(SubcommandsOnCase, ConstraintsFromLabelsAreParcs) {
  const std::string kCase = "parc/cases/" + GetParam() + "/";
  const fs::path dir = test_dir();
  const nlohmann::json parc = read_json(shared(kCase + "constraints.json"));
  for (const std::string projection : {"parc", "closest"}) {
    SCOPED_TRACE(projection);
    const fs::path out = dir / ("bc_" + projection + ".json");
    const CliResult r = run_cli({"constraints", "--char", shared("parc/humanoid.xml"), "--motion",
                                 shared(kCase + "input.pkl"), "--projection", projection, "--out",
                                 out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json ours = read_json(out);
    ASSERT_EQ(ours.size(), parc.size());
    nlohmann::json points = nlohmann::json::array();
    for (size_t b = 0; b < ours.size(); ++b) {
      ASSERT_EQ(ours[b].size(), parc[b].size()) << b;
      for (size_t k = 0; k < ours[b].size(); ++k) {
        EXPECT_EQ(ours[b][k]["start_frame"], parc[b][k]["start_frame"]);
        EXPECT_EQ(ours[b][k]["end_frame"], parc[b][k]["end_frame"]);
        if (projection == "parc") {
          EXPECT_LT(max_abs_diff(ours[b][k]["point"], parc[b][k]["point"]), 0.01) << b << " " << k;
        }
        points.push_back(ours[b][k]["point"]);
      }
    }
    ASSERT_GT(points.size(), 0u);
    if (projection != "closest") continue;
    std::ofstream(dir / "q.json") << points.dump();
    ASSERT_EQ(run_cli({"sdf", "--terrain", shared(kCase + "input.json"), "--backend", "heightfield",
                       "--points", (dir / "q.json").string(), "--out",
                       (dir / "d.json").string()}).exit_code, 0);
    for (const auto& v : read_json(dir / "d.json")["value"]) EXPECT_LT(std::abs(v.get<double>()), 1e-6);
  }
  EXPECT_EQ(run_cli({"constraints", "--char", shared("parc/humanoid.xml"), "--motion",
                     shared(kCase + "input.pkl"), "--projection", "sgd", "--out",
                     (dir / "x.json").string()}).exit_code, 2);
}

TEST_P(SubcommandsOnCase, SdfBackendsAgreeOnTheCaseTerrain) {
  const std::string kCase = "parc/cases/" + GetParam() + "/";
  const fs::path dir = test_dir();
  // Points around the character's first frame.
  const nlohmann::json ref = read_json(shared(kCase + "reference.json"));
  nlohmann::json points = nlohmann::json::array();
  for (const auto& p : ref["fk"]["body_pos"][0]) points.push_back(p);
  std::ofstream(dir / "q.json") << points.dump();
  nlohmann::json results[2];
  const char* backends[] = {"heightfield", "embree"};
  for (int k = 0; k < 2; ++k) {
    const CliResult r = run_cli({"sdf", "--terrain", shared(kCase + "input.json"), "--backend",
                                 backends[k], "--points", (dir / "q.json").string(), "--out",
                                 (dir / (std::string(backends[k]) + ".json")).string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    results[k] = read_json(dir / (std::string(backends[k]) + ".json"));
    ASSERT_EQ(results[k]["value"].size(), points.size());
    ASSERT_EQ(results[k]["gradient"].size(), points.size());
  }
  EXPECT_LT(max_abs_diff(results[0]["value"], results[1]["value"]), 1e-5);
  // The pelvis of a standing character is above the ground.
  EXPECT_GT(results[0]["value"][0].get<double>(), 0.3);
}

TEST_P(SubcommandsOnCase, ConvertRoundTripsThroughJsonAndMimicKit) {
  const std::string kCase = "parc/cases/" + GetParam() + "/";
  const fs::path dir = test_dir();
  const std::string character = shared("parc/humanoid.xml");
  ASSERT_EQ(run_cli({"convert", shared(kCase + "input.pkl"), (dir / "a.json").string(), "--char",
                     character}).exit_code, 0);
  ASSERT_EQ(run_cli({"convert", (dir / "a.json").string(), (dir / "b.pkl").string(), "--char",
                     character}).exit_code, 0);
  ASSERT_EQ(run_cli({"convert", (dir / "b.pkl").string(), (dir / "m.pkl").string(), "--char",
                     character, "--format", "mimickit"}).exit_code, 0);
  auto fk = [&](const fs::path& motion) {
    const fs::path out = dir / (motion.stem().string() + "_fk.json");
    EXPECT_EQ(run_cli({"fk", "--char", character, "--motion", motion.string(), "--out",
                       out.string()}).exit_code, 0);
    return read_json(out)["body_pos"];
  };
  const nlohmann::json original = fk(shared(kCase + "input.pkl"));
  EXPECT_LT(max_abs_diff(fk(dir / "b.pkl"), original), 1e-6);
  EXPECT_LT(max_abs_diff(fk(dir / "m.pkl"), original), 1e-5);
  // Without a character there is no dof layout: a usage error.
  EXPECT_EQ(run_cli({"convert", shared(kCase + "input.pkl"), (dir / "c.json").string()}).exit_code, 2);
}

INSTANTIATE_TEST_SUITE_P(Parc, SubcommandsOnCase, ::testing::Values("teaser", "sfu"));

// The same tools on the project's own example: its character (with a mesh geom), its
// heightfield inside the motion file and its overhang mesh.
TEST(SubcommandsTest, EveryToolRunsOnTheBundledExample) {
  const fs::path dir = test_dir();
  ASSERT_EQ(run_cli({"example", "--out-dir", (dir / "ex").string()}).exit_code, 0);
  const fs::path ex = dir / "ex";
  const std::string character = (ex / "humanoid_example.xml").string();
  const std::string motion = (ex / "walk_stairs.pkl").string();

  ASSERT_EQ(run_cli({"fk", "--char", character, "--motion", motion, "--out",
                     (dir / "fk.json").string()}).exit_code, 0);
  const nlohmann::json fk = read_json(dir / "fk.json");
  const size_t bodies = fk["body_names"].size();
  EXPECT_EQ(bodies, 15u);
  EXPECT_EQ(fk["body_pos"].size(), 195u);

  ASSERT_EQ(run_cli({"points", "--char", character, "--config", (ex / "example.yaml").string(),
                     "--out", (dir / "p.json").string()}).exit_code, 0);
  const nlohmann::json points = read_json(dir / "p.json");
  ASSERT_EQ(points.size(), bodies);
  size_t most = 0;
  for (const auto& b : points) most = std::max(most, b.size());
  EXPECT_EQ(most, 48u);  // the head's mesh geom: mesh_num_points in example.yaml

  ASSERT_EQ(run_cli({"constraints", "--char", character, "--motion", motion, "--out",
                     (dir / "bc.json").string()}).exit_code, 0);
  nlohmann::json constraint_points = nlohmann::json::array();
  for (const auto& b : read_json(dir / "bc.json"))
    for (const auto& c : b) constraint_points.push_back(c["point"]);
  EXPECT_GE(constraint_points.size(), 2u);  // both feet step
  std::ofstream(dir / "cq.json") << constraint_points.dump();
  ASSERT_EQ(run_cli({"sdf", "--terrain", motion, "--points", (dir / "cq.json").string(), "--out",
                     (dir / "cd.json").string()}).exit_code, 0);
  for (const auto& v : read_json(dir / "cd.json")["value"]) EXPECT_LT(std::abs(v.get<double>()), 1e-6);

  // Exact backends agree on both terrains at the first frame's body positions.
  std::ofstream(dir / "q.json") << fk["body_pos"][0].dump();
  auto sdf = [&](const std::string& terrain, const std::string& backend) {
    const fs::path out = dir / ("d_" + backend + ".json");
    EXPECT_EQ(run_cli({"sdf", "--terrain", terrain, "--backend", backend, "--points",
                       (dir / "q.json").string(), "--out", out.string()}).exit_code, 0);
    return read_json(out)["value"];
  };
  EXPECT_LT(max_abs_diff(sdf(motion, "heightfield"), sdf(motion, "embree")), 1e-5);
  const std::string overhang = (ex / "overhang_terrain.obj").string();
  EXPECT_LT(max_abs_diff(sdf(overhang, "embree"), sdf(overhang, "mesh-exact")), 1e-6);

  ASSERT_EQ(run_cli({"convert", motion, (dir / "w.json").string(), "--char", character}).exit_code, 0);
  ASSERT_EQ(run_cli({"convert", (dir / "w.json").string(), (dir / "m.pkl").string(), "--char",
                     character, "--format", "mimickit"}).exit_code, 0);
  ASSERT_EQ(run_cli({"fk", "--char", character, "--motion", (dir / "m.pkl").string(), "--out",
                     (dir / "fk_m.json").string()}).exit_code, 0);
  EXPECT_LT(max_abs_diff(read_json(dir / "fk_m.json")["body_pos"], fk["body_pos"]), 1e-5);

  const CliResult eval = run_cli({"eval", "--char", character, "--motion", motion, "--config",
                                  (ex / "example.yaml").string()});
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  const nlohmann::json terms = nlohmann::json::parse(eval.out);
  EXPECT_GT(terms["PENETRATION_LOSS"].get<double>(), 50.0);  // the example is sunk on purpose
  EXPECT_EQ(terms["ROOT_POS_LOSS"].get<double>(), 0.0);      // target = source
}

TEST(SubcommandsTest, ExampleIsDeterministicForItsSeed) {
  const fs::path dir = test_dir();
  for (const char* name : {"a", "b"})
    ASSERT_EQ(run_cli({"example", "--out-dir", (dir / name).string(), "--seed", "5"}).exit_code, 0);
  ASSERT_EQ(run_cli({"example", "--out-dir", (dir / "c").string(), "--seed", "6"}).exit_code, 0);
  for (const char* file : {"walk_stairs.pkl", "overhang_terrain.obj", "clips/walk_seed51.pkl",
                           "humanoid_example.xml", "example.yaml"})
    EXPECT_EQ(read_all(dir / "a" / file), read_all(dir / "b" / file)) << file;
  EXPECT_NE(read_all(dir / "a/walk_stairs.pkl"), read_all(dir / "c/walk_stairs.pkl"));
  // The character it writes is the project's example/humanoid_example.xml.
  EXPECT_EQ(read_all(dir / "a/humanoid_example.xml"),
            read_all(std::string(MOTIONOPT_SOURCE_DIR) + "/example/humanoid_example.xml"));
}

}  // namespace
}  // namespace motionopt
