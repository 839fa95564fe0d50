// PLANT (contact_model: plant): pair weights by hand, the value of a hand-made motion, its
// gradient against central differences on a plane, a ball and the exact heightfield, thread
// determinism, and that it replaces SLIDING only in plant mode.
#include "optim/plant_term.h"

#include <tbb/global_control.h>

#include <memory>

#include "geometry/heightfield_sdf.h"
#include "optim/motion_objective.h"
#include "optim/motion_problem.h"
#include "optim/pseudo_huber.h"
#include "optim_test_support.h"
#include "tests/common/finite_difference.h"

namespace motionopt {
namespace {

ContactModelOptions plant_options(int blend = 2, PlantTarget target = PlantTarget::kAnchor) {
  ContactModelOptions o;
  o.model = ContactModel::kPlant;
  o.blend_frames = blend;
  o.target = target;
  return o;
}

LossWeights plant_only() {
  LossWeights w = LossWeights::none();
  w.w_plant = 1.0;
  return w;
}

TEST(PlantPairWeights, RampInAndOutOfEachRun) {
  // One body, labels over 10 frames: run 1..7 (pairs 1..6), a lone frame 9 (no pair).
  const std::vector<double> c = {0, 1, 1, 1, 1, 1, 1, 1, 0, 1};
  const std::vector<double> m = plant_pair_weights(c, 10, 1, plant_options(2));
  const std::vector<double> expected = {0, 1.0 / 3, 2.0 / 3, 1, 1, 2.0 / 3, 1.0 / 3, 0, 0};
  ASSERT_EQ(m.size(), expected.size());
  for (size_t i = 0; i < m.size(); ++i) EXPECT_DOUBLE_EQ(m[i], expected[i]) << i;
  // No blending: every pair of the run at full weight; soft labels scale it.
  const std::vector<double> soft = {0.8, 0.6, 1.0, 0.2};
  const std::vector<double> m0 = plant_pair_weights(soft, 4, 1, plant_options(0));
  EXPECT_DOUBLE_EQ(m0[0], 0.6);
  EXPECT_DOUBLE_EQ(m0[1], 0.6);
  EXPECT_DOUBLE_EQ(m0[2], 0.0);  // 0.2 is not in contact
}

// A character of one root body with two points, sliding 1 cm per frame in x and rising 2 mm.
Model one_body_model() {
  ModelSpec spec;
  Body root;
  root.name = "foot";
  root.parent = -1;
  root.joint = JointType::kRoot;
  Geom g;
  g.type = GeomType::kSphere;
  g.size = Vec3(0.05, 0, 0);
  root.geoms.push_back(g);
  spec.bodies.push_back(root);
  assign_dof_layout(spec);
  return Model(spec);
}

MotionFrames sliding_motion(int T) {
  MotionFrames m;
  m.fps = 30;
  for (int t = 0; t < T; ++t) {
    m.root_pos.push_back(Vec3(0.01 * t, 0, 0.3 + 0.002 * t));
    m.root_rot.push_back(Quat::Identity());
    m.contacts.push_back({t == 0 ? 0.0 : 1.0});
  }
  m.joint_rot.assign(T, {});
  return m;
}

const BodyPoints kTwoPoints = {{Vec3(0.1, 0, 0), Vec3(-0.1, 0, 0)}};

TEST(PlantTerm, StepValueOfASlidingBodyByHand) {
  const Model model = one_body_model();
  const testing::PlaneSdf plane(Vec3::UnitZ(), 0.0);
  MotionProblem problem(model, sliding_motion(5), kTwoPoints, &plane, {}, plant_only(),
                        ProblemKind::kTerrainContact, plant_options(1, PlantTarget::kStep));
  ASSERT_TRUE(problem.enabled(LossType::kPlant));
  EXPECT_FALSE(problem.enabled(LossType::kSliding));
  // Run 1..4, pairs 1..3 with ramps 1/2, 1, 1/2; each point steps sqrt(0.01^2 + 0.002^2).
  const double rho = pseudo_huber(0.01 * 0.01 + 0.002 * 0.002, kSlidingHuberScale).value;
  const double value = problem.evaluate(problem.source().params, nullptr).losses[LossType::kPlant];
  EXPECT_NEAR(value, 2.0 * rho, 1e-15);
}

TEST(PlantTerm, AnchorValueOfASlidingBodyByHand) {
  const Model model = one_body_model();
  const testing::PlaneSdf plane(Vec3::UnitZ(), 0.0);
  MotionProblem problem(model, sliding_motion(5), kTwoPoints, &plane, {}, plant_only(),
                        ProblemKind::kTerrainContact, plant_options(1, PlantTarget::kAnchor));
  // Run 1..4 with ramps 1/2, 1, 1, 1/2. The anchors: the mean positions (x offset 0.025,
  // z 0.305) moved down onto the plane z = 0, so frame t is off by (0.01 t - 0.025, 0,
  // 0.3 + 0.002 t) at both points.
  double expected = 0.0;
  const double ramp[] = {0, 0.5, 1, 1, 0.5};
  for (int t = 1; t <= 4; ++t) {
    const Vec3 e(0.01 * t - 0.025, 0, 0.3 + 0.002 * t);
    expected += ramp[t] * pseudo_huber(e.squaredNorm(), kSlidingHuberScale).value;
  }
  const double value = problem.evaluate(problem.source().params, nullptr).losses[LossType::kPlant];
  EXPECT_NEAR(value, expected, 1e-12);
}

enum class Terrain { kPlane, kBall, kHeightfield };

class PlantGradient : public ::testing::TestWithParam<std::tuple<Terrain, PlantTarget>> {};

TEST_P(PlantGradient, MatchesCentralDifferences) {
  const auto [terrain, target] = GetParam();
  const Model model = testing::make_test_model();
  const BodyPoints points = testing::make_test_body_points(model);
  const Heightfield hf = testing::make_test_heightfield();
  std::unique_ptr<SignedDistance> sdf;
  switch (terrain) {
    case Terrain::kPlane:
      sdf = std::make_unique<testing::PlaneSdf>(Vec3(0.1, -0.2, 1.0), 0.4);
      break;
    case Terrain::kBall:
      sdf = std::make_unique<testing::BallSdf>(Vec3(0.3, 0.2, -2.6), 3.0);
      break;
    default:
      sdf = std::make_unique<HeightfieldSignedDistance>(hf);
  }
  const int T = 12;
  for (unsigned seed : {1u, 2u, 3u}) {
    const MotionFrames source = testing::random_motion(model, T, seed);
    MotionProblem problem(model, source, points, sdf.get(),
                          testing::make_test_constraints(model, T), plant_only(),
                          ProblemKind::kTerrainContact, plant_options(2, target));
    const MotionParams at = testing::perturbed(problem.source().params, 0.05, seed + 10);
    ASSERT_GT(problem.evaluate(at, nullptr).losses[LossType::kPlant], 0.0);
    MotionObjective objective(problem);
    std::vector<double> x;
    pack_params(at, x);
    const Eigen::VectorXd xv = Eigen::Map<Eigen::VectorXd>(x.data(), x.size());
    Eigen::VectorXd g(xv.size());
    double cost = 0;
    ASSERT_TRUE(objective.evaluate(xv.data(), &cost, g.data(), nullptr));
    auto f = [&](const Eigen::VectorXd& v) {
      double c = 0;
      objective.evaluate(v.data(), &c, nullptr, nullptr);
      return c;
    };
    testing::FiniteDifferenceOptions fd;
    fd.step = 1e-6;
    fd.fourth_order = false;
    fd.rel_tol = 1e-5;
    fd.abs_tol = 1e-8;
    EXPECT_TRUE(testing::check_gradient(f, xv, g, fd)) << "seed " << seed;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Terrains, PlantGradient,
    ::testing::Combine(::testing::Values(Terrain::kPlane, Terrain::kBall, Terrain::kHeightfield),
                       ::testing::Values(PlantTarget::kAnchor, PlantTarget::kStep)),
    [](const ::testing::TestParamInfo<PlantGradient::ParamType>& info) {
      const Terrain t = std::get<0>(info.param);
      return std::string(t == Terrain::kPlane  ? "plane"
                         : t == Terrain::kBall ? "ball"
                                               : "heightfield") +
             (std::get<1>(info.param) == PlantTarget::kAnchor ? "_anchor" : "_step");
    });

TEST(PlantTerm, SameBitsForAnyThreadCount) {
  const Model model = testing::make_test_model();
  const HeightfieldSignedDistance sdf(testing::make_test_heightfield());
  const int T = 400;  // enough frames for the loops to go parallel
  const MotionFrames source = testing::random_motion(model, T, 7);
  LossWeights w;  // every term, PLANT instead of SLIDING
  auto run = [&](int threads, MotionParams& g) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    MotionProblem problem(model, source, testing::make_test_body_points(model), &sdf,
                          testing::make_test_constraints(model, T), w, ProblemKind::kTerrainContact,
                          plant_options());
    return problem.evaluate(testing::perturbed(problem.source().params, 0.05, 3), &g).losses;
  };
  MotionParams g1, g2;
  const LossValues v1 = run(1, g1), v2 = run(2, g2);
  EXPECT_GT(v1[LossType::kPlant], 0.0);
  for (int i = 0; i < kNumLossTypes; ++i) EXPECT_EQ(v1.values[i], v2.values[i]) << i;
  EXPECT_TRUE(g1.root_pos == g2.root_pos && g1.root_exp_map == g2.root_exp_map &&
              g1.joint_dof == g2.joint_dof);
}

TEST(PlantTerm, ParcModeIsUntouched) {
  const Model model = testing::make_test_model();
  const HeightfieldSignedDistance sdf(testing::make_test_heightfield());
  const int T = 12;
  const MotionFrames source = testing::random_motion(model, T, 4);
  const LossWeights w;
  MotionProblem parc(model, source, testing::make_test_body_points(model), &sdf,
                     testing::make_test_constraints(model, T), w);
  EXPECT_FALSE(parc.enabled(LossType::kPlant));
  EXPECT_TRUE(parc.enabled(LossType::kSliding));
  EXPECT_TRUE(parc.source().plant.pair_weight.empty() && parc.source().plant.anchor.empty());
  MotionProblem plant(model, source, testing::make_test_body_points(model), &sdf,
                      testing::make_test_constraints(model, T), w, ProblemKind::kTerrainContact,
                      plant_options());
  const MotionParams p = testing::perturbed(parc.source().params, 0.05, 9);
  const LossValues a = parc.evaluate(p, nullptr).losses, b = plant.evaluate(p, nullptr).losses;
  EXPECT_EQ(a[LossType::kPlant], 0.0);
  EXPECT_GT(b[LossType::kPlant], 0.0);
  EXPECT_EQ(b[LossType::kSliding], 0.0);
  for (LossType t : {LossType::kRootPos, LossType::kJointRot, LossType::kPenetration,
                     LossType::kContact, LossType::kBodyConstraint, LossType::kJerk})
    EXPECT_EQ(a[t], b[t]) << loss_type_name(t);
}

TEST(PlantTerm, BadOptionsAreRefused) {
  const Model model = testing::make_test_model();
  const testing::PlaneSdf plane(Vec3::UnitZ(), 0.0);
  ContactModelOptions o = plant_options(-1);
  try {
    MotionProblem p(model, testing::random_motion(model, 5, 1),
                    testing::make_test_body_points(model), &plane, {}, LossWeights(),
                    ProblemKind::kTerrainContact, o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("blend_frames"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace motionopt
