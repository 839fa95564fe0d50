#include "experiments/app/optimization_options.h"

#include <gtest/gtest.h>

#include <cmath>

namespace motionopt {
namespace {

TEST(OptimizationOptionsTest, EveryOptimizerKeyOfTheConfigReachesTheOptions) {
  const Config config = load_config_from_string(
      "optimizer: lbfgs\nnum_iters: 17\nstep_size: 0.004\nstop_at_total: 12.5\n"
      "w_sliding: 3\nw_joint_limits: 2\ncontact_model: plant\nplant_blend_frames: 5\n"
      "plant_target: step\nplant_huber_scale: 0.07\nlog_file: run.jsonl\nuse_wandb: true\n"
      "exp_name: walk\n",
      "cfg.yaml");
  const OptimizationOptions o = optimization_options(config, "clips/a.pkl", false);
  EXPECT_EQ(o.optimizer, Optimizer::kLbfgs);
  EXPECT_EQ(o.num_iters, 17);
  EXPECT_EQ(o.step_size, 0.004);
  EXPECT_EQ(o.stop_at_total, 12.5);
  EXPECT_EQ(o.weights.w_sliding, 3.0);
  EXPECT_EQ(o.weights.w_joint_limits, 2.0);
  EXPECT_EQ(o.contact.model, ContactModel::kPlant);
  EXPECT_EQ(o.contact.blend_frames, 5);
  EXPECT_EQ(o.contact.target, PlantTarget::kStep);
  EXPECT_EQ(o.contact.huber_scale, 0.07);
  EXPECT_EQ(o.log_file, "run.jsonl");
  EXPECT_TRUE(o.use_wandb);
  EXPECT_EQ(o.exp_name, "walk");
  EXPECT_FALSE(o.print_progress);
  EXPECT_FALSE(o.on_iteration);
}

TEST(OptimizationOptionsTest, DefaultsArePARCsAdamAndTheRunIsNamedByItsMotion) {
  const Config config;
  const OptimizationOptions o = optimization_options(config, "clips/walk_3.pkl", true);
  EXPECT_EQ(o.optimizer, Optimizer::kAdam);
  EXPECT_EQ(o.contact.model, ContactModel::kParc);
  EXPECT_TRUE(std::isinf(o.stop_at_total) && o.stop_at_total < 0);
  EXPECT_EQ(o.exp_name, "walk_3");
  EXPECT_TRUE(o.print_progress);
  EXPECT_EQ(optimization_options(config, "", true).exp_name, "motionopt");
  EXPECT_EQ(optimization_options(config, "", true, "python").exp_name, "python");
}

}  // namespace
}  // namespace motionopt
