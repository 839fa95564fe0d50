// The bundled example with contact_model: plant against parc (its config as the quick start
// runs it): skating removed, nothing else made worse; flickering labels steadied without a pop.
#include <gtest/gtest.h>

#include <filesystem>

#include "cli_runner.h"
#include "experiments/app/character_input.h"
#include "experiments/app/clip_input.h"
#include "experiments/app/example_generator.h"
#include "experiments/app/motion_metrics.h"
#include "experiments/app/optimize_job.h"
#include "io/motion_file.h"

namespace motionopt {
namespace {
namespace fs = std::filesystem;

struct ExampleRuns {
  fs::path dir;
  ExampleOutputs ex;
  OptimizeReport parc, plant;
  MotionFrames plant_result;
};

OptimizeReport optimize_example(const ExampleOutputs& ex, const std::string& motion,
                                const fs::path& out, const std::vector<std::string>& overrides) {
  OptimizeRequest request;
  request.config = load_config(ex.config);
  for (const std::string& o : overrides) apply_config_override(o, request.config);
  request.motion_path = motion;
  request.out_path = out.string();
  request.progress = false;
  return run_optimize(request);
}

const std::vector<std::string> kParc = {"contact_model=parc", "contact_gap_fill=0",
                                        "min_contact_run=1"};

// Both runs once for the whole suite (each is a second or so).
const ExampleRuns& runs() {
  static const ExampleRuns r = [] {
    ExampleRuns r;
    r.dir = fs::temp_directory_path() / ("motionopt_plant_example_" + std::to_string(::getpid()));
    fs::remove_all(r.dir);
    r.ex = generate_example((r.dir / "ex").string(), 1);
    r.parc = optimize_example(r.ex, r.ex.motion, r.dir / "parc.pkl", kParc);
    r.plant = optimize_example(r.ex, r.ex.motion, r.dir / "plant.pkl", {});
    r.plant_result =
        load_motion((r.dir / "plant.pkl").string(), load_character_model(r.ex.character)).motion;
    return r;
  }();
  return r;
}

TEST(PlantExample, TheExampleConfigPlants) {
  const ExampleRuns& r = runs();
  EXPECT_EQ(r.plant.contact_model, "plant");
  EXPECT_EQ(r.parc.contact_model, "parc");
  ASSERT_TRUE(r.plant.error.empty()) << r.plant.error;
  // The input skates: 2.13 m (contact points), 97% of its labelled pairs.
  EXPECT_GT(r.plant.metrics_before.skate.distance_m, 2.0);
  EXPECT_GT(r.plant.metrics_before.skate.ratio, 0.9);
}

TEST(PlantExample, SkatingIsRemoved) {
  const ExampleRuns& r = runs();
  const ContactMetrics& a = r.plant.metrics_after;
  EXPECT_LE(a.skate.distance_m, 0.02);
  EXPECT_LE(a.skate.ratio, 0.01);
  // PARC's model keeps most of it (the source's velocities are its target).
  EXPECT_GT(r.parc.metrics_after.skate.distance_m, 1.0);
}

TEST(PlantExample, PenetrationContactAndJointsStayGood) {
  const ExampleRuns& r = runs();
  const ContactMetrics& a = r.plant.metrics_after;
  EXPECT_LE(a.max_penetration_m, 0.001);
  EXPECT_LE(a.contact_distance_m, 0.005);
  EXPECT_LE(r.plant.after[LossType::kJointRot], 2.0 * r.parc.after[LossType::kJointRot]);
}

// No popping: planted feet lift off no more abruptly than PARC's sliding ones (same weights,
// the example's w_jerk 80; measured plant 0.0004 against parc 0.017; at w_jerk 1 plant was
// 2.13 against 0.12, 93% of it in the frames around a lift-off).
TEST(PlantExample, JerkIsNoHigherThanParcs) {
  const ExampleRuns& r = runs();
  EXPECT_LE(r.plant.after[LossType::kJerk], r.parc.after[LossType::kJerk]);
  EXPECT_LT(r.plant.after[LossType::kJerk], r.plant.before[LossType::kJerk]);
}

TEST(PlantExample, FlickeringLabelsAreSteadiedWithoutAPop) {
  const ExampleRuns& r = runs();
  const Model model = load_character_model(r.ex.character);
  MotionFile noisy = load_motion(r.ex.motion, model);
  // One-frame gaps in two stances of each foot and one-frame contacts in two swings.
  int flipped = 0;
  for (const char* foot : {"left_foot", "right_foot"}) {
    const int b = model.require_body(foot);
    std::vector<int> stance_mid, swing_mid;
    const int T = noisy.motion.num_frames();
    for (int t = 0; t < T;) {
      const bool on = noisy.motion.contacts[t][b] > 0.5;
      int e = t;
      while (e + 1 < T && (noisy.motion.contacts[e + 1][b] > 0.5) == on) ++e;
      if (t > 0 && e < T - 1 && e - t >= 4) (on ? stance_mid : swing_mid).push_back((t + e) / 2);
      t = e + 1;
    }
    ASSERT_GE(stance_mid.size(), 2u);
    ASSERT_GE(swing_mid.size(), 2u);
    for (int k = 0; k < 2; ++k) {
      noisy.motion.contacts[stance_mid[k]][b] = 0.0;
      noisy.motion.contacts[swing_mid[k]][b] = 1.0;
      flipped += 2;
    }
  }
  const std::string noisy_path = (r.dir / "flicker.pkl").string();
  write_motion_file(noisy_path, noisy, model, MotionFileFormat::kParcMs);
  const OptimizeReport steadied = optimize_example(r.ex, noisy_path, r.dir / "flicker_opt.pkl", {});
  EXPECT_EQ(steadied.contact_cleanup.gaps_filled, 4);
  EXPECT_EQ(steadied.contact_cleanup.runs_dropped, 4);
  EXPECT_EQ(steadied.contact_cleanup.changes.size(), static_cast<size_t>(flipped));
  const MotionFrames result = load_motion((r.dir / "flicker_opt.pkl").string(), model).motion;
  EXPECT_LE(max_foot_jump_m(model, result, r.plant_result), 0.01);
  // Without the cleanup the same labels make the feet jump.
  optimize_example(r.ex, noisy_path, r.dir / "flicker_raw.pkl",
                   {"contact_gap_fill=0", "min_contact_run=1"});
  const MotionFrames raw = load_motion((r.dir / "flicker_raw.pkl").string(), model).motion;
  EXPECT_GT(max_foot_jump_m(model, raw, r.plant_result), 0.01);
}

}  // namespace
}  // namespace motionopt
