// End-to-end: footskate --quick, then checks on what it wrote.
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>

#include "tests/experiments/programs/program_runner.h"

namespace motionopt::experiments {
namespace {

class Footskate : public testing::QuickRun<Footskate> {
 public:
  static constexpr const char* kProgram = "footskate";
  static constexpr const char* kExe = FOOTSKATE_EXE;

 protected:
  static std::map<std::pair<std::string, std::string>, std::map<std::string, nlohmann::json>>
  by_run() {
    std::map<std::pair<std::string, std::string>, std::map<std::string, nlohmann::json>> m;
    for (const auto& r : testing::table_rows(*results_, "runs"))
      m[{r.at("case"), r.at("contact_model")}] = r;
    return m;
  }
};

TEST_F(Footskate, RunsAndWritesEveryFile) {
  ASSERT_EQ(exit_code_, 0) << testing::log_of(*out_);
  testing::expect_files(*out_, {"results.json", "results.md", "runs.csv", "foot_speed.csv"});
  const auto runs = by_run();
  for (const char* c : {"example", "example-flicker", "robot", "parc-sfu", "parc-teaser"})
    for (const char* m : {"parc", "plant"}) EXPECT_TRUE(runs.count({c, m})) << c << " " << m;
  EXPECT_TRUE(runs.count({"example-flicker", "plant-raw-labels"}));
  testing::expect_all_finite(*results_, "foot_speed", {"source", "parc", "plant"});
  testing::expect_all_finite(*results_, "runs",
                             {"skate_distance_before_m", "skate_distance_after_m",
                              "skate_ratio_after", "max_penetration_after_m", "jerk_after"});
}

// Plant skates at most half as much as parc on the examples (their own iterations) and, at the
// quick run's 40 iterations, teaser. On sfu 40 iterations halve it (0.342 against parc's
// 0.684 m), no more: its labels call feet in contact that move up to 11 cm a frame (0.36 m over
// the left foot's last run), and PARC's step size 0.001 moves a joint about 1 mrad an iteration.
TEST_F(Footskate, PlantSkatesLessThanParc) {
  const auto runs = by_run();
  for (const char* c : {"example", "robot", "parc-teaser", "parc-sfu"}) {
    const double parc = runs.at({c, "parc"}).at("skate_distance_after_m");
    const double plant = runs.at({c, "plant"}).at("skate_distance_after_m");
    EXPECT_LT(plant, (std::string(c) == "parc-sfu" ? 0.6 : 0.5) * parc) << c;
  }
}

// The checks on the bundled example (its own 200 iterations, also under --quick):
// skating removed, nothing else made worse, and no popping (JERK no higher than parc's).
TEST_F(Footskate, ExamplePlantPassesTheChecks) {
  const auto runs = by_run();
  const auto& parc = runs.at({"example", "parc"});
  const auto& plant = runs.at({"example", "plant"});
  EXPECT_EQ(plant.at("iterations").get<int>(), 200);
  EXPECT_LE(plant.at("skate_distance_after_m").get<double>(), 0.02);
  EXPECT_LE(plant.at("skate_ratio_after").get<double>(), 0.01);
  EXPECT_LE(plant.at("max_penetration_after_m").get<double>(), 0.001);
  EXPECT_LE(plant.at("contact_distance_after_m").get<double>(), 0.005);
  EXPECT_LE(plant.at("joint_rot_after").get<double>(),
            2.0 * parc.at("joint_rot_after").get<double>());
  EXPECT_LE(plant.at("jerk_after").get<double>(), parc.at("jerk_after").get<double>());
}

// The flickering labels: steadied (gaps filled, short runs dropped) only in the plant run.
TEST_F(Footskate, FlickerIsReportedAndSteadied) {
  const auto runs = by_run();
  const auto& plant = runs.at({"example-flicker", "plant"});
  EXPECT_GT(plant.at("label_gaps_filled").get<int>(), 0);
  EXPECT_GT(plant.at("label_runs_dropped").get<int>(), 0);
  EXPECT_EQ(runs.at({"example-flicker", "parc"}).at("label_gaps_filled").get<int>(), 0);
  EXPECT_LE(plant.at("foot_jump_vs_steady_labels_m").get<double>(), 0.01);
  EXPECT_GT(runs.at({"example-flicker", "plant-raw-labels"})
                .at("foot_jump_vs_steady_labels_m")
                .get<double>(),
            0.01);
}

}  // namespace
}  // namespace motionopt::experiments
