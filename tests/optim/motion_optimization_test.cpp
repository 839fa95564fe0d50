// The drivers: PARC's optimization reaches PARC's result on its own cases; logs; simplified
// optimization; numerical failure handling.
#include "optim/motion_optimization.h"

#include <tbb/global_control.h>

#include <cstdio>
#include <fstream>
#include <iostream>

#include "geometry/heightfield_sdf.h"
#include "kinematics/serial_scope.h"
#include "optim/motion_problem.h"
#include "optim_test_support.h"

namespace motionopt {
namespace {

class ParcOptimization : public ::testing::TestWithParam<std::string> {};

TEST_P(ParcOptimization, ReachesPARCsLoss) {
  const testing::ParcCase c = testing::load_parc_case(GetParam());
  const HeightfieldSignedDistance sdf(c.heightfield);
  OptimizationOptions o;
  o.num_iters = static_cast<int>(c.yaml.at("num_iters"));
  o.step_size = c.yaml.at("step_size");
  o.weights = c.weights;
  o.exp_name = c.name;
  o.print_progress = false;
  OptimizationReport report;
  const MotionFrames result =
      motion_contact_optimization(c.input, c.body_points, sdf, c.model, o, c.constraints, &report);
  ASSERT_TRUE(report.ok()) << report.error;
  EXPECT_EQ(report.adam.iterations, o.num_iters);
  const double parc_total = c.reference["losses_opt"]["TOTAL"].get<double>();
  std::cout << "  " << c.name << ": TOTAL " << report.initial_losses.total() << " -> "
            << report.final_losses.total() << " after " << o.num_iters << " iterations; PARC "
            << parc_total << "\n";
  EXPECT_LE(report.final_losses.total(), 1.01 * parc_total);
  // The returned frames are the returned params; contacts are the input's.
  const LossResult again =
      motion_terrain_contact_loss(params_from_motion(c.model, result), c.input, c.body_points, sdf,
                                  c.model, c.weights, c.constraints);
  EXPECT_NEAR(again.total, report.final_losses.total(), 1e-6 * again.total);
  EXPECT_EQ(result.contacts, c.input.contacts);
  EXPECT_EQ(result.num_frames(), c.input.num_frames());
}

INSTANTIATE_TEST_SUITE_P(Cases, ParcOptimization, ::testing::Values("teaser", "sfu"));

class ParcOptimizationLbfgs : public ::testing::TestWithParam<std::string> {};

TEST_P(ParcOptimizationLbfgs, ReachesPARCsLoss) {
  const testing::ParcCase c = testing::load_parc_case(GetParam());
  const HeightfieldSignedDistance sdf(c.heightfield);
  OptimizationOptions o;
  o.optimizer = Optimizer::kLbfgs;
  o.num_iters = static_cast<int>(c.yaml.at("num_iters"));
  o.weights = c.weights;
  o.print_progress = false;
  OptimizationReport report;
  const MotionFrames result =
      motion_contact_optimization(c.input, c.body_points, sdf, c.model, o, c.constraints, &report);
  ASSERT_TRUE(report.ok()) << report.error;
  const double parc_total = c.reference["losses_opt"]["TOTAL"].get<double>();
  std::cout << "  " << c.name << ": L-BFGS TOTAL " << report.initial_losses.total() << " -> "
            << report.final_losses.total() << " after " << report.iterations << " steps, "
            << report.evaluations << " evaluations; PARC " << parc_total << " after " << o.num_iters
            << " Adam steps\n";
  EXPECT_LE(report.final_losses.total(), 1.01 * parc_total);
  EXPECT_GE(report.evaluations, report.iterations);
  EXPECT_EQ(report.evaluations, report.lbfgs.evaluations);
  const LossResult again =
      motion_terrain_contact_loss(params_from_motion(c.model, result), c.input, c.body_points, sdf,
                                  c.model, c.weights, c.constraints);
  EXPECT_NEAR(again.total, report.final_losses.total(), 1e-6 * again.total);
}

// PARC's num_iters as L-BFGS steps. Measured on the rounded kinks (the default): TEASER 70.70
// after 200 steps and 247 evaluations (PARC 74.05), SFU 14.77 after 100 and 117 (PARC 23.05);
// on the exact loss 72.88 after 219 and 16.16 after 118; with a scalar H0 TEASER was at 81.86
// after 200 steps and needed 2154 evaluations to reach 1.01 x PARC.
INSTANTIATE_TEST_SUITE_P(Cases, ParcOptimizationLbfgs, ::testing::Values("teaser", "sfu"));

// Time to quality: L-BFGS on the rounded kinks (its default) against the exact loss, both
// stopped at PARC's final TOTAL, which the exact TOTAL of the returned motion must reach.
// Measured: TEASER 66 evaluations against 127, SFU 33 against 32.
TEST(MotionContactOptimization, LbfgsOnRoundedKinksReachesPARCsTotalInFewerEvaluations) {
  for (const std::string name : {"teaser", "sfu"}) {
    SCOPED_TRACE(name);
    const testing::ParcCase c = testing::load_parc_case(name);
    const HeightfieldSignedDistance sdf(c.heightfield);
    const double parc_total = c.reference["losses_opt"]["TOTAL"].get<double>();
    OptimizationOptions o;
    o.optimizer = Optimizer::kLbfgs;
    o.num_iters = 1000;
    o.stop_at_total = parc_total;
    o.weights = c.weights;
    o.print_progress = false;
    auto run = [&](double smoothing) {
      o.lbfgs_smoothing = smoothing;
      OptimizationReport report;
      motion_contact_optimization(c.input, c.body_points, sdf, c.model, o, c.constraints, &report);
      EXPECT_TRUE(report.ok()) << report.error;
      EXPECT_EQ(report.lbfgs.termination, LbfgsTermination::kUserStop);
      EXPECT_LE(report.final_losses.total(), parc_total);
      // The report's losses are the exact ones.
      const LossResult exact = motion_terrain_contact_loss(report.params, c.input, c.body_points,
                                                           sdf, c.model, c.weights, c.constraints);
      EXPECT_EQ(exact.total, report.final_losses.total());
      return report.evaluations;
    };
    const int exact = run(0.0);
    const int rounded = run(OptimizationOptions{}.lbfgs_smoothing);
    std::cout << "  " << name << ": evaluations to PARC's TOTAL, exact " << exact << ", rounded "
              << rounded << "\n";
    if (name == "teaser") {
      EXPECT_LT(rounded, exact);
    }
    EXPECT_LE(rounded, exact + 5);
  }
}

TEST(MotionContactOptimization, LbfgsIsBitIdenticalForOneAndTwoThreadsOnTeaser) {
  const testing::ParcCase c = testing::load_parc_case("teaser");
  const HeightfieldSignedDistance sdf(c.heightfield);
  OptimizationOptions o;
  o.optimizer = Optimizer::kLbfgs;
  o.num_iters = 40;
  o.weights = c.weights;
  o.print_progress = false;
  auto run = [&](int threads, OptimizationReport& report) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    motion_contact_optimization(c.input, c.body_points, sdf, c.model, o, c.constraints, &report);
  };
  OptimizationReport one, two;
  run(1, one);
  run(2, two);
  ASSERT_TRUE(one.ok() && two.ok()) << one.error << two.error;
  EXPECT_EQ(one.evaluations, two.evaluations);
  EXPECT_EQ(one.final_losses.total(), two.final_losses.total());
  EXPECT_TRUE(one.params.root_pos == two.params.root_pos);
  EXPECT_TRUE(one.params.root_exp_map == two.params.root_exp_map);
  EXPECT_TRUE(one.params.joint_dof == two.params.joint_dof);
}

// Small problems run on the calling thread alone (motion_contact_optimization says why):
// SFU has 15 x 304 body points, TEASER 58 x 304.
TEST(MotionContactOptimization, RunsProblemsUnderNineThousandPointsOnOneThread) {
  for (const char* name : {"sfu", "teaser"}) {
    const testing::ParcCase c = testing::load_parc_case(name);
    const HeightfieldSignedDistance sdf(c.heightfield);
    OptimizationOptions o;
    o.num_iters = 2;
    o.weights = c.weights;
    o.print_progress = false;
    bool serial = false;
    o.on_iteration = [&](int, double, const LossValues&) {
      serial = SerialScope::active();
      return true;
    };
    OptimizationReport report;
    motion_contact_optimization(c.input, c.body_points, sdf, c.model, o, c.constraints, &report);
    ASSERT_TRUE(report.ok()) << report.error;
    const bool small = std::string(name) == "sfu";  // 15 x 304 points; TEASER 58 x 304
    EXPECT_EQ(serial, small) << name;
    EXPECT_EQ(runs_on_one_thread(c.input.num_frames(), c.body_points), small) << name;
    EXPECT_FALSE(SerialScope::active());  // closed with the optimization
  }
}

TEST(MotionContactOptimization, WritesOneJsonLinePerLoggedIteration) {
  const Model model = testing::make_test_model();
  const Heightfield hf = testing::make_test_heightfield();
  const HeightfieldSignedDistance sdf(hf);
  const MotionFrames source = testing::random_motion(model, 10, 3);
  OptimizationOptions o;
  o.num_iters = 60;
  o.exp_name = "unit";
  o.log_file = std::string(MOTIONOPT_BINARY_DIR) + "/optim_log_test.jsonl";
  o.print_progress = false;
  OptimizationReport report;
  motion_contact_optimization(source, testing::make_test_body_points(model), sdf, model, o,
                              testing::make_test_constraints(model, 10), &report);
  std::ifstream in(o.log_file);
  std::string line;
  std::vector<int> iterations;
  while (std::getline(in, line)) {
    const nlohmann::json j = nlohmann::json::parse(line);
    iterations.push_back(j["Iteration"].get<int>());
    EXPECT_EQ(j["exp_name"], "unit");
    for (const char* key :
         {"Time (min)", "TOTAL WEIGHTED LOSS", "ROOT_POS_LOSS", "PENETRATION_LOSS", "CONTACT_LOSS",
          "SLIDING_LOSS", "BODY_CONSTRAINT_LOSS", "JERK_LOSS"})
      EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(iterations, (std::vector<int>{0, 25, 50}));
  EXPECT_LT(report.final_losses.total(), report.initial_losses.total());
  std::remove(o.log_file.c_str());
}

// The report's "before" comes from the optimizer's first evaluation (with a gradient, after no
// other): it must be, bit for bit, the loss of the source evaluated on its own.
TEST(MotionContactOptimization, InitialLossesAreTheSourcesLossBitForBit) {
  const Model model = testing::make_test_model();
  const Heightfield hf = testing::make_test_heightfield();
  const HeightfieldSignedDistance sdf(hf);
  const MotionFrames source = testing::random_motion(model, 14, 3);
  const BodyPoints points = testing::make_test_body_points(model);
  const BodyConstraints constraints = testing::make_test_constraints(model, 14);
  OptimizationOptions o;
  o.weights.max_jerk = 300;
  o.print_progress = false;
  const LossResult alone = motion_terrain_contact_loss(params_from_motion(model, source), source,
                                                       points, sdf, model, o.weights, constraints);
  for (Optimizer optimizer : {Optimizer::kAdam, Optimizer::kLbfgs}) {
    for (int iterations : {0, 1, 20}) {
      SCOPED_TRACE(std::string(optimizer == Optimizer::kAdam ? "adam" : "lbfgs") + ", " +
                   std::to_string(iterations) + " iterations");
      o.optimizer = optimizer;
      o.num_iters = iterations;
      OptimizationReport report;
      motion_contact_optimization(source, points, sdf, model, o, constraints, &report);
      ASSERT_TRUE(report.ok()) << report.error;
      EXPECT_EQ(report.initial_losses.total(), alone.total);
      for (const auto& [type, value] : alone.losses)
        EXPECT_EQ(report.initial_losses[type], value) << loss_type_name(type);
    }
  }
}

TEST(SimplifiedMotionOptimization, LowersItsLossAndKeepsContacts) {
  const Model model = testing::make_test_model();
  const MotionFrames source = testing::random_motion(model, 12, 5);
  OptimizationOptions o;
  o.num_iters = 50;
  o.step_size = 0.01;
  o.print_progress = false;
  OptimizationReport report;
  const MotionFrames out = simplified_motion_optimization(source, model, o, &report);
  ASSERT_TRUE(report.ok());
  EXPECT_GT(report.initial_losses[LossType::kJerkSimple], 0.0);
  EXPECT_LT(report.final_losses.total(), report.initial_losses.total());
  EXPECT_EQ(report.final_losses[LossType::kPenetration], 0.0);
  EXPECT_EQ(out.contacts, source.contacts);
  const LossResult r = simplified_motion_loss(report.params, source, model, o.weights);
  EXPECT_EQ(r.losses.count(LossType::kPenetration), 0u);
  EXPECT_EQ(r.losses.count(LossType::kJerkSimple), 1u);
  EXPECT_DOUBLE_EQ(r.total, report.final_losses.total());
}

TEST(SimplifiedMotionOptimization, OnIterationSeesEveryEvaluationAndCanStop) {
  const Model model = testing::make_test_model();
  const MotionFrames source = testing::random_motion(model, 12, 5);
  OptimizationOptions o;
  o.num_iters = 50;
  o.step_size = 0.01;
  o.print_progress = false;
  std::vector<int> seen;
  std::vector<double> totals;
  o.on_iteration = [&](int iteration, double, const LossValues& losses) {
    seen.push_back(iteration);
    totals.push_back(losses.total());
    return iteration < 3;
  };
  OptimizationReport report;
  simplified_motion_optimization(source, model, o, &report);
  EXPECT_EQ(seen, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(report.adam.termination, AdamTermination::kUserStop);
  EXPECT_EQ(report.adam.iterations, 3);
  EXPECT_EQ(report.evaluations, 4) << "iterates 0 to 3 were evaluated";
  EXPECT_TRUE(report.ok());
  EXPECT_DOUBLE_EQ(totals.front(), report.initial_losses.total());
  // Stopped after evaluating iterate 3 and before stepping: that iterate is returned.
  EXPECT_DOUBLE_EQ(totals.back(), report.final_losses.total());
}

// Finite everywhere except above z = `ceiling`, where it answers NaN.
class CeilingNanSdf : public SignedDistance {
 public:
  explicit CeilingNanSdf(double ceiling) : ceiling_(ceiling) {}
  void query(const Vec3* p, std::size_t count, double* v, Vec3* g) const override {
    for (std::size_t i = 0; i < count; ++i) {
      v[i] = p[i].z() > ceiling_ ? std::nan("") : p[i].z();
      if (g) g[i] = Vec3::UnitZ();
    }
  }
  std::string name() const override { return "ceiling-nan"; }
  std::size_t memory_bytes() const override { return 0; }

 private:
  double ceiling_;
};

TEST(MotionContactOptimization, NaNStopsTheRunNamingTheTermAndReturnsTheLastFiniteIterate) {
  const Model model = testing::make_test_model();
  MotionFrames source = testing::random_motion(model, 8, 3, /*height=*/-0.5, /*noise=*/0.0);
  // Everything starts below the ground; penetration pushes up until a point crosses z = 0.2.
  CeilingNanSdf sdf(0.2);
  OptimizationOptions o;
  o.num_iters = 5000;
  o.step_size = 0.01;
  o.weights = LossWeights::none();
  o.weights.w_penetration = 1;
  o.print_progress = false;
  OptimizationReport report;
  const MotionFrames out = motion_contact_optimization(
      source, testing::make_test_body_points(model), sdf, model, o, {}, &report);
  ASSERT_FALSE(report.ok());
  EXPECT_NE(report.error.find("PENETRATION_LOSS"), std::string::npos) << report.error;
  EXPECT_LT(report.adam.iterations, o.num_iters);
  EXPECT_TRUE(std::isfinite(report.final_losses.total()));
  for (const Vec3& p : out.root_pos) EXPECT_TRUE(p.allFinite());
}

TEST(MotionContactOptimization, LbfgsStopsAtANaNInItsLineSearchNamingTheTerm) {
  const Model model = testing::make_test_model();
  MotionFrames source = testing::random_motion(model, 8, 3, /*height=*/-0.5, /*noise=*/0.0);
  // Line-search trials overshoot upwards through z = 0.2, where the SDF is NaN.
  CeilingNanSdf sdf(0.2);
  OptimizationOptions o;
  o.optimizer = Optimizer::kLbfgs;
  o.num_iters = 5000;
  o.weights = LossWeights::none();
  o.weights.w_penetration = 1;
  o.print_progress = false;
  OptimizationReport report;
  const MotionFrames out = motion_contact_optimization(
      source, testing::make_test_body_points(model), sdf, model, o, {}, &report);
  ASSERT_FALSE(report.ok());
  EXPECT_EQ(report.lbfgs.termination, LbfgsTermination::kNumericalFailure);
  EXPECT_NE(report.error.find("PENETRATION_LOSS"), std::string::npos) << report.error;
  EXPECT_LT(report.iterations, o.num_iters);
  EXPECT_TRUE(std::isfinite(report.final_losses.total()));
  EXPECT_LE(report.final_losses.total(), report.initial_losses.total());
  for (const Vec3& p : out.root_pos) EXPECT_TRUE(p.allFinite());
}

}  // namespace
}  // namespace motionopt
