// The sole rule of BODY_CONSTRAINT (ours); PARC's sphere and box rules are checked in
// motion_problem_test and parc_parity_test.
#include "optim/body_constraint_term.h"

#include <gtest/gtest.h>

#include "geometry/terrain.h"
#include "optim/approx_body_constraints.h"
#include "optim/motion_objective.h"
#include "optim/motion_problem.h"
#include "optim_test_support.h"
#include "tests/common/finite_difference.h"

namespace motionopt {
namespace {

LossWeights constraints_only() {
  LossWeights w = LossWeights::none();
  w.w_body_constraints = 1.0;
  return w;
}

TEST(BodyConstraintSoleRule, ValueIsTheDistanceBeyondTheRadiusPerSolePoint) {
  const Model model = testing::make_test_model();
  const BodyPoints points = testing::make_test_body_points(model);
  testing::PlaneSdf plane(Vec3(0, 0, 1), 0.0);
  const MotionFrames source = testing::random_motion(model, 3, 1);
  const int thigh = model.require_body("thigh");
  BodyStates states;
  forward_kinematics(model, source, states);
  // Points 1 and 4 of the thigh, targets 5 cm and 1 cm from where they are at frame 1.
  BodyConstraint c;
  c.start_frame = c.end_frame = 1;
  c.sole_points = {1, 4};
  c.sole_radius = 0.02;
  for (int i : c.sole_points)
    c.sole_targets.push_back(states.rotation(1, thigh) * points[thigh][i] +
                             states.position(1, thigh));
  c.sole_targets[0] += Vec3(0.03, 0.0, 0.04);
  c.sole_targets[1] += Vec3(0.0, 0.01, 0.0);
  BodyConstraints constraints(model.num_bodies());
  constraints[thigh] = {c};
  MotionProblem problem(model, source, points, &plane, constraints, constraints_only());
  EXPECT_NEAR(problem.evaluate(problem.source().params, nullptr).losses[LossType::kBodyConstraint],
              0.05 - 0.02, 1e-12);
}

TEST(BodyConstraintSoleRule, GradientMatchesCentralDifferences) {
  const Model model = testing::make_test_model();
  const BodyPoints points = testing::make_test_body_points(model);
  const Terrain terrain = terrain_from_heightfield(testing::make_test_heightfield());
  testing::PlaneSdf plane(Vec3(0, 0, 1), 0.0);
  for (unsigned seed : {1u, 2u}) {
    const MotionFrames source = testing::random_motion(model, 12, seed);
    ApproxBodyConstraintOptions options;
    options.feet = {"thigh"};
    options.hands = {};
    options.body_points = &points;
    options.sole_height = 0.08;
    const BodyConstraints constraints =
        compute_approx_body_constraints(source, model, terrain, options);
    ASSERT_FALSE(constraints[model.require_body("thigh")].empty());
    MotionProblem problem(model, source, points, &plane, constraints, constraints_only());
    const MotionParams target = testing::perturbed(problem.source().params, 0.05, seed + 10);
    ASSERT_GT(problem.evaluate(target, nullptr).losses[LossType::kBodyConstraint], 0.0);
    MotionObjective objective(problem);
    std::vector<double> x;
    pack_params(target, x);
    const Eigen::VectorXd xv = Eigen::Map<Eigen::VectorXd>(x.data(), x.size());
    Eigen::VectorXd g(xv.size());
    double cost = 0;
    ASSERT_TRUE(objective.evaluate(xv.data(), &cost, g.data(), nullptr));
    auto f = [&](const Eigen::VectorXd& y) {
      double value = 0;
      objective.evaluate(y.data(), &value, nullptr, nullptr);
      return value;
    };
    testing::FiniteDifferenceOptions fd;
    fd.step = 1e-6;
    fd.fourth_order = false;
    fd.rel_tol = 1e-5;
    fd.abs_tol = 1e-7;
    EXPECT_TRUE(testing::check_gradient(f, xv, g, fd)) << "seed " << seed;
  }
}

}  // namespace
}  // namespace motionopt
