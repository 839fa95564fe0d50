#include "optim/joint_limit_term.h"

#include <gtest/gtest.h>

#include "optim/adam.h"
#include "optim/motion_objective.h"
#include "optim/motion_problem.h"
#include "optim_test_support.h"
#include "tests/common/finite_difference.h"

namespace motionopt {
namespace {

// The shared test model with a range on its one hinge (foot) and per-hinge ranges on a
// spherical body (thigh), which the term does not apply.
Model limited_model() {
  ModelSpec spec = testing::make_test_model().spec();
  spec.bodies[2].limits.lower = {-0.2};
  spec.bodies[2].limits.upper = {0.1};
  spec.bodies[1].limits.lower = {-0.5, -0.5, -0.5};
  spec.bodies[1].limits.upper = {0.5, 0.5, 0.5};
  return Model(spec);
}

LossWeights joint_limits_only() {
  LossWeights w = LossWeights::none();
  w.w_joint_limits = 1.0;
  return w;
}

TEST(JointLimitTerm, SumsSquaredDistancesOutsideHingeRangesOnly) {
  const Model model = limited_model();
  const int foot = model.body(2).dof_offset, thigh = model.body(1).dof_offset;
  MotionFrames source = testing::random_motion(model, 4, 1);
  const BodyPoints points = testing::make_test_body_points(model);
  testing::PlaneSdf plane(Vec3(0, 0, 1), 0.0);
  MotionProblem problem(model, source, points, &plane, BodyConstraints(model.num_bodies()),
                        joint_limits_only());
  MotionParams p = MotionParams::zeros(4, model.num_dofs());
  p.joint_dof(0, foot) = 0.5;                               // 0.4 above
  p.joint_dof(1, foot) = -0.5;                              // 0.3 below
  p.joint_dof(2, foot) = 0.05;                              // inside
  p.joint_dof(3, foot) = 0.1;                               // on the bound
  for (int t = 0; t < 4; ++t) p.joint_dof(t, thigh) = 2.0;  // outside its hinge range: ignored
  const Evaluation e = problem.evaluate(p, nullptr);
  EXPECT_NEAR(e.losses[LossType::kJointLimit], 0.16 + 0.09, 1e-15);
  EXPECT_NEAR(e.losses.total(), 0.25, 1e-15);

  const JointLimitViolations v = joint_limit_violations(model, p);
  EXPECT_EQ(v.dof_frames, 2);
  EXPECT_NEAR(v.worst_rad, 0.4, 1e-15);
  EXPECT_EQ(v.worst_body, "foot");
  EXPECT_EQ(v.worst_frame, 0);
  const JointLimitCoverage c = joint_limit_coverage(model);
  EXPECT_EQ(c.limited_hinges, 1);
  EXPECT_EQ(c.unlimited_hinges, 0);
  EXPECT_EQ(c.spherical_with_ranges, 1);
}

TEST(JointLimitTerm, GradientMatchesCentralDifferences) {
  const Model model = limited_model();
  const BodyPoints points = testing::make_test_body_points(model);
  testing::PlaneSdf plane(Vec3(0, 0, 1), 0.0);
  for (unsigned seed : {1u, 2u, 3u}) {
    const MotionFrames source = testing::random_motion(model, 10, seed);
    MotionProblem problem(model, source, points, &plane, BodyConstraints(model.num_bodies()),
                          joint_limits_only());
    const MotionParams target = testing::perturbed(problem.source().params, 0.3, seed + 10);
    const JointLimitViolations v = joint_limit_violations(model, target);
    ASSERT_GT(v.dof_frames, 2) << "too few violations for the check to mean anything";
    ASSERT_LT(v.dof_frames, 10) << "every frame outside: the inside branch goes untested";
    MotionObjective objective(problem);
    std::vector<double> x;
    pack_params(target, x);
    const Eigen::VectorXd xv = Eigen::Map<Eigen::VectorXd>(x.data(), x.size());
    Eigen::VectorXd g(xv.size());
    double cost = 0;
    ASSERT_TRUE(objective.evaluate(xv.data(), &cost, g.data(), nullptr));
    auto f = [&](const Eigen::VectorXd& y) {
      double c = 0;
      objective.evaluate(y.data(), &c, nullptr, nullptr);
      return c;
    };
    testing::FiniteDifferenceOptions fd;
    fd.step = 1e-6;
    fd.fourth_order = false;
    fd.rel_tol = 1e-6;
    fd.abs_tol = 1e-8;
    EXPECT_TRUE(testing::check_gradient(f, xv, g, fd)) << "seed " << seed;
  }
}

TEST(JointLimitTerm, ZeroByDefaultWeightSoTotalsStayParcs) {
  EXPECT_EQ(LossWeights().w_joint_limits, 0.0);
  const Model model = limited_model();
  const BodyPoints points = testing::make_test_body_points(model);
  testing::PlaneSdf plane(Vec3(0, 0, 1), 0.0);
  const MotionFrames source = testing::random_motion(model, 8, 4);
  MotionProblem problem(model, source, points, &plane, BodyConstraints(model.num_bodies()),
                        LossWeights());
  const MotionParams target = testing::perturbed(problem.source().params, 0.3, 5);
  const Evaluation e = problem.evaluate(target, nullptr);
  EXPECT_GT(e.losses[LossType::kJointLimit], 0.0);  // reported ...
  LossWeights plus = LossWeights();
  plus.w_joint_limits = 1.0;
  MotionProblem with(model, source, points, &plane, BodyConstraints(model.num_bodies()), plus);
  const Evaluation f = with.evaluate(target, nullptr);
  // ... but not in TOTAL at weight 0.
  EXPECT_NEAR(f.losses.total() - e.losses.total(), e.losses[LossType::kJointLimit], 1e-9);
}

TEST(JointLimitTerm, AdamBringsHingesBackInsideTheirRange) {
  const Model model = limited_model();
  const int foot = model.body(2).dof_offset;
  const BodyPoints points = testing::make_test_body_points(model);
  testing::PlaneSdf plane(Vec3(0, 0, 1), -5.0);
  MotionParams p = params_from_motion(model, testing::random_motion(model, 6, 9));
  for (int t = 0; t < 6; ++t) p.joint_dof(t, foot) = 0.6 - 0.25 * t;  // 0.6 .. -0.65
  MotionFrames like = testing::random_motion(model, 6, 9);
  const MotionFrames source = motion_from_params(model, p, like);
  ASSERT_GT(joint_limit_violations(model, p).worst_rad, 0.4);
  LossWeights w;
  w.w_joint_limits = 1000.0;
  MotionProblem problem(model, source, points, &plane, BodyConstraints(model.num_bodies()), w);
  MotionObjective objective(problem);
  std::vector<double> x;
  pack_params(problem.source().params, x);
  AdamOptions adam;
  adam.max_iterations = 400;
  adam.learning_rate = 0.01;
  adam_minimize(objective, adam, x);
  MotionParams out;
  unpack_params(x.data(), 6, model.num_dofs(), out);
  EXPECT_LT(joint_limit_violations(model, out).worst_rad, 0.01);
}

}  // namespace
}  // namespace motionopt
