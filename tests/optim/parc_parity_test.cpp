// PARC parity: every term and the gradient of TOTAL on PARC's own cases (shared/parc/cases),
// with PARC's body points, constraints and weights, on the exact heightfield backend.
#include <iostream>
#include <random>

#include "geometry/heightfield_sdf.h"
#include "optim/motion_problem.h"
#include "optim_test_support.h"

namespace motionopt {
namespace {

MotionParams gradient_from_json(const nlohmann::json& g, int dofs) {
  const int T = static_cast<int>(g["root_pos"].size());
  MotionParams p = MotionParams::zeros(T, dofs);
  for (int t = 0; t < T; ++t) {
    for (int k = 0; k < 3; ++k) {
      p.root_pos(t, k) = g["root_pos"][t][k].get<double>();
      p.root_exp_map(t, k) = g["root_rot_expmap"][t][k].get<double>();
    }
    for (int d = 0; d < dofs; ++d) p.joint_dof(t, d) = g["joint_dof"][t][d].get<double>();
  }
  return p;
}

// How much each term moves when the params move by float32 rounding (PARC computes in float32
// at coordinates of ~25 m, where one ulp is ~2e-6 m): the largest change over a few jitters
// of that size. Terms of a few 1e-3 summed over a handful of points carry that much noise.
LossValues float32_noise(MotionProblem& problem, const MotionParams& at) {
  const LossValues base = problem.evaluate(at, nullptr).losses;
  LossValues noise;
  for (unsigned s = 0; s < 5; ++s) {
    MotionParams j = at;
    std::mt19937 rng(s);
    for (int i = 0; i < j.root_pos.size(); ++i)
      j.root_pos.data()[i] += std::uniform_real_distribution<double>(-1e-6, 1e-6)(rng);
    for (int i = 0; i < j.joint_dof.size(); ++i)
      j.joint_dof.data()[i] += std::uniform_real_distribution<double>(-6e-8, 6e-8)(rng);
    const LossValues v = problem.evaluate(j, nullptr).losses;
    for (int i = 0; i < kNumLossTypes; ++i)
      noise.values[i] = std::max(noise.values[i], std::abs(v.values[i] - base.values[i]));
  }
  return noise;
}

// Within 1e-4 relative, or 1e-6 absolute, or (reported separately) within twice the float32
// noise of the term at this motion.
void expect_losses_match(const LossValues& ours, const nlohmann::json& parc,
                         const std::string& what, const LossValues& noise) {
  for (int i = 0; i < kNumLossTypes; ++i) {
    const LossType type = static_cast<LossType>(i);
    const char* name = loss_type_name(type);
    if (!parc.contains(name)) continue;
    const double expected = parc[name].get<double>();
    const double got = ours[type];
    const double abs_err = std::abs(got - expected);
    const double rel_err = abs_err / std::max(std::abs(expected), 1e-30);
    const bool strict = rel_err <= 1e-4 || abs_err <= 1e-6;
    std::cout << "  " << what << " " << name << ": ours " << got << ", PARC " << expected
              << ", abs err " << abs_err << ", rel err " << rel_err
              << (strict ? "" : ", beyond 1e-4/1e-6; float32 noise of the term ")
              << (strict ? "" : std::to_string(noise[type])) << "\n";
    EXPECT_TRUE(strict || abs_err <= 2.0 * noise[type])
        << what << " " << name << ": ours " << got << ", PARC " << expected;
  }
}

void expect_gradient_matches(const MotionParams& ours, const MotionParams& parc,
                             const std::string& what) {
  const char* names[3] = {"root_pos", "root_rot_expmap", "joint_dof"};
  const RowMatrix* a[3] = {&ours.root_pos, &ours.root_exp_map, &ours.joint_dof};
  const RowMatrix* b[3] = {&parc.root_pos, &parc.root_exp_map, &parc.joint_dof};
  for (int k = 0; k < 3; ++k) {
    const double cosine = a[k]->cwiseProduct(*b[k]).sum() / (a[k]->norm() * b[k]->norm());
    const double rel = (*a[k] - *b[k]).norm() / b[k]->norm();
    std::cout << "  " << what << " grad " << names[k] << ": cosine " << cosine << ", rel norm err "
              << rel << "\n";
    EXPECT_GE(cosine, 0.9999) << what << " " << names[k];
    EXPECT_LE(rel, 1e-3) << what << " " << names[k];
  }
}

class ParcParity : public ::testing::TestWithParam<std::string> {};

TEST_P(ParcParity, LossesAndGradientsMatchPARC) {
  const testing::ParcCase c = testing::load_parc_case(GetParam());
  const HeightfieldSignedDistance sdf(c.heightfield);
  MotionProblem problem(c.model, c.input, c.body_points, &sdf, c.constraints, c.weights);
  ASSERT_EQ(problem.num_points_per_frame(), c.reference["points_per_frame"].get<int>());

  MotionParams grad;
  const Evaluation src = problem.evaluate(problem.source().params, &grad);
  ASSERT_TRUE(src.ok()) << src.error;
  expect_losses_match(src.losses, c.reference["losses_src"], c.name + " src",
                      float32_noise(problem, problem.source().params));
  expect_gradient_matches(grad, gradient_from_json(c.reference["grad_src"], c.model.num_dofs()),
                          c.name + " src");

  const MotionParams target = params_from_motion(c.model, c.parc_opt);
  const LossValues opt_noise = float32_noise(problem, target);
  const Evaluation opt = problem.evaluate(target, &grad);
  ASSERT_TRUE(opt.ok()) << opt.error;
  expect_losses_match(opt.losses, c.reference["losses_opt"], c.name + " opt", opt_noise);
  expect_gradient_matches(grad, gradient_from_json(c.reference["grad_opt"], c.model.num_dofs()),
                          c.name + " opt");
}

INSTANTIATE_TEST_SUITE_P(Cases, ParcParity, ::testing::Values("teaser", "sfu"));

}  // namespace
}  // namespace motionopt
