// The evaluator: every term's gradient against central finite differences on random motions
// over analytic terrains and the exact heightfield; thread-count determinism; error reports.
#include "optim/motion_problem.h"

#include <tbb/global_control.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <random>

#include "geometry/heightfield_mesh.h"
#include "geometry/heightfield_sdf.h"
#include "geometry/procedural_terrain.h"
#include "geometry/sdf_factory.h"
#include "geometry/terrain.h"
#include "optim/adam.h"
#include "optim/motion_objective.h"
#include "optim/soft_hinge.h"
#include "optim_test_support.h"
#include "tests/common/far_floor_scene.h"
#include "tests/common/finite_difference.h"
#include "tests/common/sloppy_meshes.h"
#include "tests/common/temp_dir.h"

namespace motionopt {
namespace {

using testing::block_sizes;
using testing::blocks;

struct FdResult {
  double analytic_norm = 0, numeric_norm = 0, error_norm = 0;
  bool bit_identical = true;
};

FdResult finite_difference(MotionProblem& problem, const MotionParams& at, double h) {
  MotionParams grad;
  problem.evaluate(at, &grad);
  MotionParams x = at;
  FdResult r;
  std::vector<double*> xb = blocks(x);
  std::vector<double*> gb = blocks(grad);
  const std::vector<int> sizes = block_sizes(x);
  for (size_t k = 0; k < xb.size(); ++k) {
    for (int i = 0; i < sizes[k]; ++i) {
      const double x0 = xb[k][i];
      xb[k][i] = x0 + h;
      const double fp = problem.evaluate(x, nullptr).losses.total();
      xb[k][i] = x0 - h;
      const double fm = problem.evaluate(x, nullptr).losses.total();
      xb[k][i] = x0;
      const double numeric = (fp - fm) / (2 * h);
      const double analytic = gb[k][i];
      r.analytic_norm += analytic * analytic;
      r.numeric_norm += numeric * numeric;
      r.error_norm += (analytic - numeric) * (analytic - numeric);
      if (analytic != numeric) r.bit_identical = false;
    }
  }
  r.analytic_norm = std::sqrt(r.analytic_norm);
  r.numeric_norm = std::sqrt(r.numeric_norm);
  r.error_norm = std::sqrt(r.error_norm);
  return r;
}

LossWeights only(LossType type) {
  LossWeights w = LossWeights::none();
  w.max_jerk = 300.0;  // threshold 0.011 m per frame^3: some jerks above, some below
  switch (type) {
    case LossType::kRootPos:
      w.w_root_pos = 1;
      break;
    case LossType::kRootRot:
      w.w_root_rot = 1;
      break;
    case LossType::kJointRot:
      w.w_joint_rot = 1;
      break;
    case LossType::kSmoothness:
      w.w_smoothness = 1;
      break;
    case LossType::kPenetration:
      w.w_penetration = 1;
      break;
    case LossType::kContact:
      w.w_contact = 1;
      break;
    case LossType::kSliding:
      w.w_sliding = 1;
      break;
    case LossType::kBodyConstraint:
      w.w_body_constraints = 1;
      break;
    case LossType::kJerk:
      w.w_jerk = 1;
      break;
    case LossType::kJerkSimple:
      w.w_jerk = 1;
      break;
    default:
      break;
  }
  return w;
}

// kVdb / kVdbCoarse: the heightfield's OpenVDB level set (trilinear inside its band, then the
// exact far field, or first the coarse grid), the interpolants the optimizer differentiates.
enum class TerrainKind { kPlane, kBall, kHeightfield, kVdb, kVdbCoarse };
std::unique_ptr<SignedDistance> make_terrain(TerrainKind kind, const Heightfield& hf) {
  switch (kind) {
    case TerrainKind::kPlane:
      return std::make_unique<testing::PlaneSdf>(Vec3(0.1, -0.2, 1.0), 0.4);
    case TerrainKind::kBall:
      return std::make_unique<testing::BallSdf>(Vec3(0.3, 0.2, -2.6), 3.0);
    case TerrainKind::kVdb:
    case TerrainKind::kVdbCoarse: {
      SdfOptions options;
      options.backend = "vdb";
      options.voxel_size = 0.02;
      options.vdb_far_field = kind == TerrainKind::kVdb ? "exact" : "coarse";
      return make_signed_distance(terrain_from_heightfield(hf), options);
    }
    default:
      return std::make_unique<HeightfieldSignedDistance>(hf);
  }
}
const char* terrain_name(TerrainKind k) {
  switch (k) {
    case TerrainKind::kPlane:
      return "plane";
    case TerrainKind::kBall:
      return "ball";
    case TerrainKind::kVdb:
      return "vdb";
    case TerrainKind::kVdbCoarse:
      return "vdbcoarse";
    default:
      return "heightfield";
  }
}
bool piecewise(TerrainKind k) { return k != TerrainKind::kPlane && k != TerrainKind::kBall; }

class TermGradient : public ::testing::TestWithParam<std::tuple<LossType, TerrainKind>> {};

TEST_P(TermGradient, MatchesCentralDifferences) {
  const auto [type, terrain_kind] = GetParam();
  const Model model = testing::make_test_model();
  const BodyPoints points = testing::make_test_body_points(model);
  const Heightfield hf = testing::make_test_heightfield();
  const std::unique_ptr<SignedDistance> sdf = make_terrain(terrain_kind, hf);
  const int T = 12;
  const BodyConstraints constraints = testing::make_test_constraints(model, T);
  const ProblemKind kind =
      type == LossType::kJerkSimple ? ProblemKind::kSimplified : ProblemKind::kTerrainContact;
  for (unsigned seed : {1u, 2u, 3u}) {
    const MotionFrames source = testing::random_motion(model, T, seed);
    MotionProblem problem(model, source, points, sdf.get(), constraints, only(type), kind);
    const MotionParams target = testing::perturbed(problem.source().params, 0.05, seed + 10);
    const double value = problem.evaluate(target, nullptr).losses[type];
    ASSERT_GT(value, 0.0) << loss_type_name(type)
                          << " is 0 on this motion; the check means nothing";
    // Smaller steps on the blocky heightfield and the voxel grids so fewer differences
    // straddle a kink (a column edge, a voxel face).
    const double h = piecewise(terrain_kind) ? 1e-7 : 1e-6;
    const FdResult r = finite_difference(problem, target, h);
    SCOPED_TRACE(std::string(loss_type_name(type)) + " on " + terrain_name(terrain_kind) +
                 ", seed " + std::to_string(seed));
    EXPECT_GT(r.analytic_norm, 0.0);
    EXPECT_FALSE(r.bit_identical);
    EXPECT_LE(r.error_norm, 1e-5 * std::max(1.0, r.numeric_norm))
        << "analytic |g| = " << r.analytic_norm << ", numeric |g| = " << r.numeric_norm;
    // Coordinate by coordinate with the project's shared checker, where the terrain is smooth
    // (on the blocky heightfield and the grids a coordinate may straddle a kink).
    if (!piecewise(terrain_kind)) {
      MotionObjective objective(problem);
      std::vector<double> x;
      pack_params(target, x);
      Eigen::VectorXd xv = Eigen::Map<Eigen::VectorXd>(x.data(), x.size());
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
      fd.abs_tol = 1e-7;
      EXPECT_TRUE(testing::check_gradient(f, xv, g, fd));
    }
  }
}

std::string term_test_name(const ::testing::TestParamInfo<TermGradient::ParamType>& info) {
  std::string n = loss_type_name(std::get<0>(info.param));
  n = n.substr(0, n.size() - 5);  // drop _LOSS
  std::string out;
  for (char c : n)
    if (c != '_') out += c;
  return out + "_" + terrain_name(std::get<1>(info.param));
}

INSTANTIATE_TEST_SUITE_P(
    AllTerms, TermGradient,
    ::testing::Combine(
        ::testing::Values(LossType::kRootPos, LossType::kRootRot, LossType::kJointRot,
                          LossType::kSmoothness, LossType::kPenetration, LossType::kContact,
                          LossType::kSliding, LossType::kBodyConstraint, LossType::kJerk,
                          LossType::kJerkSimple),
        ::testing::Values(TerrainKind::kPlane, TerrainKind::kBall, TerrainKind::kHeightfield)),
    term_test_name);

// The terms that read the terrain, on both vdb interpolants.
INSTANTIATE_TEST_SUITE_P(
    TerrainTermsOnVdb, TermGradient,
    ::testing::Combine(::testing::Values(LossType::kPenetration, LossType::kContact),
                       ::testing::Values(TerrainKind::kVdb, TerrainKind::kVdbCoarse)),
    term_test_name);

TEST(SoftHinge, RoundsTheKinkFromBelowAndIsExactAtZeroWidth) {
  const double mu = 0.01;
  for (double x = -0.03; x <= 0.03; x += 0.00037) {
    const SoftHinge s = soft_hinge(x, mu);
    const double hinge = std::max(0.0, x);
    EXPECT_LE(s.value, hinge) << x;
    EXPECT_GE(s.value, hinge - 0.5 * mu) << x;
    if (x <= 0.0) {
      EXPECT_EQ(s.value, 0.0) << x;  // culled points must add exactly nothing
    }
    const double h = 1e-7;
    const double numeric = (soft_hinge(x + h, mu).value - soft_hinge(x - h, mu).value) / (2 * h);
    EXPECT_NEAR(s.slope, numeric, 1e-6) << x;
  }
  // Continuous where the pieces meet.
  EXPECT_NEAR(soft_hinge(mu * (1 - 1e-12), mu).value, soft_hinge(mu * (1 + 1e-12), mu).value,
              1e-12);
  EXPECT_NEAR(soft_hinge(mu * (1 - 1e-12), mu).slope, soft_hinge(mu * (1 + 1e-12), mu).slope, 1e-9);
  for (double x : {-1.0, 0.0, 2.0}) {
    EXPECT_EQ(soft_hinge(x, 0.0).value, std::max(0.0, x));
    EXPECT_EQ(soft_hinge(x, 0.0).slope, x >= 0.0 ? 1.0 : 0.0);
  }
  EXPECT_TRUE(std::isnan(soft_hinge(std::nan(""), mu).value));
}

// The rounded JERK, PENETRATION and CONTACT (L-BFGS's default): gradients against central
// differences, and culling must change no bit of them (a point it leaves unqueried adds 0).
TEST(MotionProblem, RoundedKinksMatchCentralDifferencesAndCulling) {
  const Model model = testing::make_test_model();
  const BodyPoints points = testing::make_test_body_points(model);
  const Heightfield hf = testing::make_test_heightfield();
  const int T = 12;
  for (TerrainKind kind : {TerrainKind::kPlane, TerrainKind::kBall, TerrainKind::kHeightfield}) {
    const std::unique_ptr<SignedDistance> sdf = make_terrain(kind, hf);
    for (LossType type : {LossType::kJerk, LossType::kPenetration, LossType::kContact}) {
      SCOPED_TRACE(std::string(loss_type_name(type)) + " on " + terrain_name(kind));
      const MotionFrames source = testing::random_motion(model, T, 4);
      MotionProblem problem(model, source, points, sdf.get(), {}, only(type));
      MotionProblem full(model, source, points, sdf.get(), {}, only(type));
      full.set_distance_bound(nullptr);
      // Wider than most distances from the kinks (JERK's third differences reach decimetres
      // here), so that the rounded part is what the differences see.
      const double width = type == LossType::kJerk ? 0.5 : 0.02;
      problem.set_kink_smoothing(width);
      full.set_kink_smoothing(width);
      const MotionParams target = testing::perturbed(problem.source().params, 0.05, 21);
      const double rounded = problem.evaluate(target, nullptr).losses[type];
      ASSERT_GT(rounded, 0.0);
      problem.set_kink_smoothing(0.0);
      const double exact = problem.evaluate(target, nullptr).losses[type];
      problem.set_kink_smoothing(width);
      EXPECT_LT(rounded, exact);
      MotionParams g1, g2;
      const LossValues v1 = problem.evaluate(target, &g1).losses;
      const LossValues v2 = full.evaluate(target, &g2).losses;
      EXPECT_EQ(v1[type], v2[type]);
      EXPECT_TRUE(g1.root_pos == g2.root_pos && g1.root_exp_map == g2.root_exp_map &&
                  g1.joint_dof == g2.joint_dof);
      const FdResult r = finite_difference(problem, target, piecewise(kind) ? 1e-7 : 1e-6);
      EXPECT_GT(r.analytic_norm, 0.0);
      EXPECT_LE(r.error_norm, 1e-5 * std::max(1.0, r.numeric_norm))
          << "analytic |g| = " << r.analytic_norm << ", numeric |g| = " << r.numeric_norm;
    }
  }
}

TEST(MotionProblem, TotalIsTheWeightedSumOfTerms) {
  const Model model = testing::make_test_model();
  const BodyPoints points = testing::make_test_body_points(model);
  testing::BallSdf sdf(Vec3(0.3, 0.2, -2.6), 3.0);
  const MotionFrames source = testing::random_motion(model, 10, 7);
  LossWeights w;
  w.max_jerk = 300;
  MotionProblem problem(model, source, points, &sdf, testing::make_test_constraints(model, 10), w);
  const MotionParams target = testing::perturbed(problem.source().params, 0.05, 8);
  const LossValues v = problem.evaluate(target, nullptr).losses;
  const double expected =
      w.w_root_pos * v[LossType::kRootPos] + w.w_root_rot * v[LossType::kRootRot] +
      w.w_joint_rot * v[LossType::kJointRot] + w.w_smoothness * v[LossType::kSmoothness] +
      w.w_penetration * v[LossType::kPenetration] + w.w_contact * v[LossType::kContact] +
      w.w_sliding * v[LossType::kSliding] + w.w_body_constraints * v[LossType::kBodyConstraint] +
      w.w_jerk * v[LossType::kJerk];
  EXPECT_NEAR(v.total(), expected, 1e-12 * std::abs(expected));
  for (LossType t : {LossType::kPenetration, LossType::kContact, LossType::kSliding,
                     LossType::kBodyConstraint, LossType::kJerk})
    EXPECT_GT(v[t], 0.0) << loss_type_name(t);
}

TEST(MotionProblem, ZeroWeightSkipsContactAndSliding) {
  const Model model = testing::make_test_model();
  testing::BallSdf sdf(Vec3(0.3, 0.2, -2.6), 3.0);
  const MotionFrames source = testing::random_motion(model, 8, 9);
  LossWeights w;
  w.w_contact = 0;
  w.w_sliding = 0;
  MotionProblem problem(model, source, testing::make_test_body_points(model), &sdf, {}, w);
  EXPECT_FALSE(problem.enabled(LossType::kContact));
  EXPECT_FALSE(problem.enabled(LossType::kSliding));
  const LossValues v =
      problem.evaluate(testing::perturbed(problem.source().params, 0.05, 1), nullptr).losses;
  EXPECT_EQ(v[LossType::kContact], 0.0);
  EXPECT_EQ(v[LossType::kSliding], 0.0);
}

TEST(MotionProblem, BitIdenticalForOneAndTwoThreadsOnTeaser) {
  const testing::ParcCase c = testing::load_parc_case("teaser");
  const HeightfieldSignedDistance sdf(c.heightfield);
  MotionProblem problem(c.model, c.input, c.body_points, &sdf, c.constraints, c.weights);
  const MotionParams target = params_from_motion(c.model, c.parc_opt);
  auto run = [&](int threads, MotionParams& g) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    return problem.evaluate(target, &g).losses;
  };
  MotionParams g1, g2;
  const LossValues v1 = run(1, g1);
  const LossValues v2 = run(2, g2);
  for (int i = 0; i < kNumLossTypes; ++i) EXPECT_EQ(v1.values[i], v2.values[i]) << i;
  EXPECT_TRUE(g1.root_pos == g2.root_pos && g1.root_exp_map == g2.root_exp_map &&
              g1.joint_dof == g2.joint_dof);
}

TEST(MotionProblem, KeepsTheFkWorkspaceAcrossEvaluations) {
  const Model model = testing::make_test_model();
  testing::BallSdf sdf(Vec3(0.3, 0.2, -2.6), 3.0);
  const MotionFrames source = testing::random_motion(model, 12, 5);
  MotionProblem problem(model, source, testing::make_test_body_points(model), &sdf,
                        testing::make_test_constraints(model, 12), LossWeights{});
  const MotionParams target = testing::perturbed(problem.source().params, 0.05, 6);
  problem.evaluate(target, nullptr);
  EXPECT_EQ(problem.fk_workspace().frame_adjoints.size(), 0u);  // no VJP without a gradient
  MotionParams g1, g2, g3;
  problem.evaluate(target, &g1);
  const std::vector<Vec3>& scratch = problem.fk_workspace().frame_adjoints;
  EXPECT_EQ(scratch.size(), 2u * 12 * model.num_bodies());  // both adjoints of every frame
  const Vec3* data = scratch.data();
  const size_t capacity = scratch.capacity();
  problem.evaluate(target, &g2);
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    problem.evaluate(target, &g3);
  }
  // The scratch served again without moving or growing, and reuse changes no bit.
  EXPECT_EQ(scratch.data(), data);
  EXPECT_EQ(scratch.capacity(), capacity);
  for (const MotionParams* g : {&g2, &g3})
    EXPECT_TRUE(g1.root_pos == g->root_pos && g1.root_exp_map == g->root_exp_map &&
                g1.joint_dof == g->joint_dof);
}

TEST(MotionProblem, NaNParamsReachTheLoss) {
  const Model model = testing::make_test_model();
  const Heightfield hf = testing::make_test_heightfield();
  HeightfieldSignedDistance sdf(hf);
  const MotionFrames source = testing::random_motion(model, 8, 2);
  LossWeights w = LossWeights::none();
  w.w_penetration = 1;
  MotionProblem problem(model, source, testing::make_test_body_points(model), &sdf, {}, w);
  MotionParams p = problem.source().params;
  p.joint_dof(3, 0) = std::nan("");
  const Evaluation e = problem.evaluate(p, nullptr);
  EXPECT_FALSE(e.ok());
  EXPECT_NE(e.error.find("PENETRATION_LOSS"), std::string::npos) << e.error;
}

TEST(MotionProblem, BitIdenticalForOneAndTwoThreads) {
  const Model model = testing::make_test_model();
  const Heightfield hf = testing::make_test_heightfield();
  HeightfieldSignedDistance sdf(hf);
  // Long enough that every parallel loop really splits.
  const int T = 400;
  const MotionFrames source = testing::random_motion(model, T, 4);
  LossWeights w;
  w.max_jerk = 300;
  MotionProblem problem(model, source, testing::make_test_body_points(model), &sdf,
                        testing::make_test_constraints(model, T), w);
  const MotionParams target = testing::perturbed(problem.source().params, 0.05, 5);
  auto run = [&](int threads, MotionParams& g) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    return problem.evaluate(target, &g).losses;
  };
  MotionParams g1, g2;
  const LossValues v1 = run(1, g1);
  const LossValues v2 = run(2, g2);
  for (int i = 0; i < kNumLossTypes; ++i) EXPECT_EQ(v1.values[i], v2.values[i]) << i;
  EXPECT_TRUE(g1.root_pos == g2.root_pos);
  EXPECT_TRUE(g1.root_exp_map == g2.root_exp_map);
  EXPECT_TRUE(g1.joint_dof == g2.joint_dof);
}

// An evaluation runs every term's frame pass in one loop and their gathers with the reverse
// pass; profiling runs each term's passes alone. The two must agree bit for bit: the additions
// to each adjoint entry come in term order either way (a term adding in its frame pass what
// another term, earlier in the order, adds in its gather would change bits here).
TEST(MotionProblem, GroupedTermPassesGiveTheBitsOfTermsRunAlone) {
  const Model model = testing::make_test_model();
  const Heightfield hf = testing::make_test_heightfield();
  HeightfieldSignedDistance sdf(hf);
  const int T = 30;
  const MotionFrames source = testing::random_motion(model, T, 11);
  LossWeights w;
  w.max_jerk = 300;
  w.w_joint_limits = 1;
  LossWeights plant_weights = w;
  plant_weights.w_plant = 5;
  ContactModelOptions anchor, step;
  anchor.model = step.model = ContactModel::kPlant;
  step.target = PlantTarget::kStep;
  struct Case {
    const char* name;
    LossWeights weights;
    ContactModelOptions contact;
  };
  for (const Case& c : {Case{"parc", w, {}}, Case{"plant anchor", plant_weights, anchor},
                        Case{"plant step", plant_weights, step}}) {
    SCOPED_TRACE(c.name);
    MotionProblem problem(model, source, testing::make_test_body_points(model), &sdf,
                          testing::make_test_constraints(model, T), c.weights,
                          ProblemKind::kTerrainContact, c.contact);
    for (unsigned seed : {12u, 13u}) {
      const MotionParams target = testing::perturbed(problem.source().params, 0.05, seed);
      MotionParams grouped, alone;
      problem.set_profiling(false);
      const LossValues v1 = problem.evaluate(target, &grouped).losses;
      problem.set_profiling(true);
      const LossValues v2 = problem.evaluate(target, &alone).losses;
      for (int i = 0; i < kNumLossTypes; ++i) EXPECT_EQ(v1.values[i], v2.values[i]) << i;
      EXPECT_TRUE(grouped.root_pos == alone.root_pos);
      EXPECT_TRUE(grouped.root_exp_map == alone.root_exp_map);
      EXPECT_TRUE(grouped.joint_dof == alone.joint_dof);
      for (LossType t : {LossType::kSmoothness, LossType::kBodyConstraint, LossType::kJerk})
        EXPECT_GT(v1[t], 0.0) << loss_type_name(t);
      // PLANT takes SLIDING's place.
      const bool plant = c.contact.model == ContactModel::kPlant;
      EXPECT_GT(v1[plant ? LossType::kPlant : LossType::kSliding], 0.0);
    }
  }
}

// A terrain that answers NaN: the evaluation names the term that saw it.
class NanSdf : public SignedDistance {
 public:
  void query(const Vec3*, std::size_t count, double* v, Vec3* g) const override {
    for (std::size_t i = 0; i < count; ++i) {
      v[i] = 1.0;
      if (g) g[i] = Vec3(std::nan(""), 0, 0);
    }
  }
  std::string name() const override { return "nan"; }
  std::size_t memory_bytes() const override { return 0; }
};

TEST(MotionProblem, NonFiniteGradientNamesTheTerm) {
  const Model model = testing::make_test_model();
  NanSdf sdf;
  const MotionFrames source = testing::random_motion(model, 8, 9);
  LossWeights w;
  MotionProblem problem(model, source, testing::make_test_body_points(model), &sdf, {}, w);
  MotionParams g;
  const Evaluation e = problem.evaluate(problem.source().params, &g);
  EXPECT_FALSE(e.ok());
  EXPECT_NE(e.error.find("CONTACT_LOSS"), std::string::npos) << e.error;
  EXPECT_EQ(e.error.find("PENETRATION_LOSS"), std::string::npos) << e.error;
}

TEST(MotionProblem, RejectsMismatchedInputs) {
  const Model model = testing::make_test_model();
  testing::PlaneSdf sdf(Vec3::UnitZ(), 0.0);
  const MotionFrames source = testing::random_motion(model, 8, 9);
  EXPECT_THROW(MotionProblem(model, source, BodyPoints(2), &sdf, {}, LossWeights()),
               std::invalid_argument);
  EXPECT_THROW(MotionProblem(model, source, testing::make_test_body_points(model), nullptr, {},
                             LossWeights()),
               std::invalid_argument);
  LossWeights bad;
  bad.w_jerk = -1;
  EXPECT_THROW(MotionProblem(model, source, testing::make_test_body_points(model), &sdf, {}, bad),
               std::invalid_argument);
}

TEST(AlignContactsToBodies, ExpandsContactBodyColumnsAndRejectsOtherWidths) {
  ModelSpec spec = testing::make_test_model().spec();
  spec.contact_bodies = {"foot", "hand"};
  const Model model(spec);
  MotionFrames m = testing::random_motion(testing::make_test_model(), 3, 1);
  for (auto& row : m.contacts) row = {0.25, 0.75};
  const auto aligned = align_contacts_to_bodies(model, m);
  EXPECT_EQ(aligned[1][model.require_body("foot")], 0.25);
  EXPECT_EQ(aligned[1][model.require_body("hand")], 0.75);
  EXPECT_EQ(aligned[1][0], 0.0);
  for (auto& row : m.contacts) row = {1, 2, 3};
  try {
    align_contacts_to_bodies(model, m);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("3 columns"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("5 (bodies) or 2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace motionopt

namespace motionopt {
namespace {

TEST(MotionProblem, QueryCullingOnRandomMotionsOverStepsChangesNothing) {
  const Model model = testing::make_test_model();
  // Random steps, and plateaus of 3 x 3 equal cells (where plain spots answer directly).
  Heightfield steps = testing::make_test_heightfield();
  Heightfield plateaus = steps;
  for (int i = 0; i < plateaus.nx; ++i)
    for (int j = 0; j < plateaus.ny; ++j)
      plateaus.height(i, j) = steps.height(i / 3 * 3, j / 3 * 3);
  for (unsigned seed = 0; seed < 20; ++seed) {
    HeightfieldSignedDistance sdf(seed % 2 ? steps : plateaus);
    const MotionFrames source =
        testing::random_motion(model, 30, seed, 0.3 + 0.05 * (seed % 8), 0.1);
    LossWeights w;
    MotionProblem culled(model, source, testing::make_test_body_points(model), &sdf,
                         testing::make_test_constraints(model, 30), w);
    MotionProblem full(model, source, testing::make_test_body_points(model), &sdf,
                       testing::make_test_constraints(model, 30), w);
    full.set_distance_bound(nullptr);
    const MotionParams p = testing::perturbed(culled.source().params, 0.05, seed);
    MotionParams g1, g2;
    const LossValues v1 = culled.evaluate(p, &g1).losses;
    const LossValues v2 = full.evaluate(p, &g2).losses;
    for (int i = 0; i < kNumLossTypes; ++i)
      EXPECT_EQ(v1.values[i], v2.values[i]) << seed << " " << i;
    EXPECT_TRUE(g1.root_pos == g2.root_pos && g1.root_exp_map == g2.root_exp_map &&
                g1.joint_dof == g2.joint_dof)
        << seed;
    EXPECT_GT(v1[LossType::kContact], 0.0);
  }
}

// The bounds culling keeps between evaluations (anchors of exact distances, balls proven
// clear, search hints) must hold after large jumps too: one problem evaluated at motions far
// apart, in turn, equals a fresh unculled evaluation every time.
void expect_culling_changes_nothing_across_jumps(const SignedDistance& sdf,
                                                 const std::string& what) {
  const Model model = testing::make_test_model();
  const MotionFrames source = testing::random_motion(model, 20, 7, 0.4, 0.1);
  MotionProblem culled(model, source, testing::make_test_body_points(model), &sdf,
                       testing::make_test_constraints(model, 20), LossWeights());
  MotionProblem full(model, source, testing::make_test_body_points(model), &sdf,
                     testing::make_test_constraints(model, 20), LossWeights());
  full.set_distance_bound(nullptr);
  for (unsigned step = 0; step < 12; ++step) {
    // Alternate small steps (the caches answer) and jumps of up to 0.4 (they must not).
    const double scale = step % 3 == 2 ? 0.4 : 0.002 * (step + 1);
    MotionParams p = testing::perturbed(culled.source().params, scale, 100 + step);
    p.root_pos.col(2).array() += (step % 4 == 3 ? -0.3 : 0.05 * step);
    MotionParams g1, g2;
    const LossValues v1 = culled.evaluate(p, &g1).losses;
    const LossValues v2 = full.evaluate(p, &g2).losses;
    for (int i = 0; i < kNumLossTypes; ++i)
      EXPECT_EQ(v1.values[i], v2.values[i]) << what << " step " << step << " term " << i;
    EXPECT_TRUE(g1.root_pos == g2.root_pos && g1.root_exp_map == g2.root_exp_map &&
                g1.joint_dof == g2.joint_dof)
        << what << " step " << step;
    if (sdf.distance_bound()) {
      EXPECT_LT(culled.last_query_count(), full.last_query_count()) << what << " step " << step;
    }
  }
}

// Low ground that ends at a tall wall, for bodies that slide into it.
Heightfield wall_heightfield() {
  Heightfield hf;
  hf.nx = hf.ny = 60;
  hf.dx = 0.05;
  hf.min_point = Eigen::Vector2d(-1.0, -1.0);
  for (int i = 0; i < hf.nx; ++i)
    for (int j = 0; j < hf.ny; ++j) hf.heights.push_back(i >= 34 ? 1.5 : 0.25);
  return hf;
}

// Contact-labelled bodies keep their candidates while their motion cannot have brought
// another point to the minimum. The root turns a little per evaluation here (so the lowest
// point of each body changes along the way) and sometimes jumps: every evaluation must equal
// an unculled one, and the kept candidates must have served some of them.
TEST(MotionProblem, KeptContactCandidatesFollowTurningBodies) {
  const Model model = testing::make_test_model();
  // Turning in place over steps (points move by the turn alone, some down), and turning while
  // sliding into the wall.
  for (const double slide : {0.0, 0.01}) {
    SCOPED_TRACE(slide);
    const Heightfield terrain = slide > 0.0 ? wall_heightfield() : testing::make_test_heightfield();
    const HeightfieldSignedDistance sdf(terrain);
    const MotionFrames source =
        testing::random_motion(model, 12, 21, slide > 0.0 ? 0.55 : 0.3, 0.05);
    MotionProblem culled(model, source, testing::make_test_body_points(model), &sdf,
                         testing::make_test_constraints(model, 12), LossWeights());
    MotionProblem full(model, source, testing::make_test_body_points(model), &sdf,
                       testing::make_test_constraints(model, 12), LossWeights());
    full.set_distance_bound(nullptr);
    std::size_t kept = 0;
    for (int step = 0; step < 60; ++step) {
      MotionParams p = culled.source().params;
      p.root_exp_map.col(0).array() += 0.01 * step;  // about 34 degrees in all
      p.root_exp_map.col(1).array() -= 0.005 * step;
      p.root_pos.col(0).array() += slide * step;
      if (slide == 0.0 && step % 20 == 19) p.root_pos.col(1).array() += 0.3;  // mark again
      MotionParams g1, g2;
      const LossValues v1 = culled.evaluate(p, &g1).losses;
      const LossValues v2 = full.evaluate(p, &g2).losses;
      for (int i = 0; i < kNumLossTypes; ++i)
        EXPECT_EQ(v1.values[i], v2.values[i]) << "step " << step << " term " << i;
      EXPECT_TRUE(g1.root_pos == g2.root_pos && g1.root_exp_map == g2.root_exp_map &&
                  g1.joint_dof == g2.joint_dof)
          << "step " << step;
      kept += culled.last_kept_candidate_bodies();
    }
    EXPECT_GT(kept, 0u);
    std::cout << "  kept candidates served " << kept << " body-frames\n";
    EXPECT_EQ(full.last_kept_candidate_bodies(), 0u);
  }
}

TEST(MotionProblem, QueryCullingAcrossLargeJumpsChangesNothing) {
  const HeightfieldSignedDistance sdf(testing::make_test_heightfield());
  ASSERT_TRUE(sdf.exact());
  expect_culling_changes_nothing_across_jumps(sdf, "heightfield");
}

// Culling keeps state between evaluations (anchors of exact distances, search hints): whole
// Adam runs must still be bit-identical to uncull ones.
TEST(MotionProblem, QueryCullingKeepsAdamRunsBitIdentical) {
  for (const std::string name : {"teaser", "sfu"}) {
    const testing::ParcCase c = testing::load_parc_case(name);
    const HeightfieldSignedDistance sdf(c.heightfield);
    MotionProblem culled(c.model, c.input, c.body_points, &sdf, c.constraints, c.weights);
    MotionProblem full(c.model, c.input, c.body_points, &sdf, c.constraints, c.weights);
    full.set_distance_bound(nullptr);
    AdamOptions o;
    o.max_iterations = 60;
    o.learning_rate = 3e-3;
    std::vector<double> x1, x2;
    pack_params(culled.source().params, x1);
    x2 = x1;
    MotionObjective f1(culled), f2(full);
    const AdamSummary s1 = adam_minimize(f1, o, x1);
    const AdamSummary s2 = adam_minimize(f2, o, x2);
    EXPECT_EQ(s1.last_cost, s2.last_cost) << name;
    EXPECT_TRUE(x1 == x2) << name;
    std::cout << "  " << name << ": last evaluation queried " << culled.last_query_count() << " of "
              << full.last_query_count() << " points\n";
  }
}

TEST(MotionProblem, QueryCullingChangesNothingButTheQueryCount) {
  for (const std::string name : {"teaser", "sfu"}) {
    const testing::ParcCase c = testing::load_parc_case(name);
    const HeightfieldSignedDistance sdf(c.heightfield);
    MotionProblem culled(c.model, c.input, c.body_points, &sdf, c.constraints, c.weights);
    MotionProblem full(c.model, c.input, c.body_points, &sdf, c.constraints, c.weights);
    full.set_distance_bound(nullptr);
    for (const MotionFrames* at : {&c.input, &c.parc_opt}) {
      const MotionParams p = params_from_motion(c.model, *at);
      MotionParams g1, g2;
      const LossValues v1 = culled.evaluate(p, &g1).losses;
      const LossValues v2 = full.evaluate(p, &g2).losses;
      for (int i = 0; i < kNumLossTypes; ++i)
        EXPECT_EQ(v1.values[i], v2.values[i]) << name << " " << i;
      EXPECT_TRUE(g1.root_pos == g2.root_pos && g1.root_exp_map == g2.root_exp_map &&
                  g1.joint_dof == g2.joint_dof)
          << name;
      EXPECT_LT(culled.last_query_count(), full.last_query_count());
      std::cout << "  " << name << ": " << culled.last_query_count() << " of "
                << full.last_query_count() << " points queried\n";
    }
  }
}

}  // namespace
}  // namespace motionopt

namespace motionopt {
namespace {

// The terms and gradient with the sdf's distance bound (culling) equal those without it, bit
// for bit, and fewer points are queried; the random motion of `seed`, perturbed.
void expect_culling_changes_nothing(const Model& model, const SignedDistance& sdf, unsigned seed,
                                    const std::string& what) {
  const MotionFrames source = testing::random_motion(model, 20, seed, 0.3 + 0.1 * seed, 0.1);
  LossWeights w;
  MotionProblem culled(model, source, testing::make_test_body_points(model), &sdf,
                       testing::make_test_constraints(model, 20), w);
  MotionProblem full(model, source, testing::make_test_body_points(model), &sdf,
                     testing::make_test_constraints(model, 20), w);
  full.set_distance_bound(nullptr);
  const MotionParams p = testing::perturbed(culled.source().params, 0.05, seed);
  MotionParams g1, g2;
  const LossValues v1 = culled.evaluate(p, &g1).losses;
  const LossValues v2 = full.evaluate(p, &g2).losses;
  EXPECT_TRUE(std::isfinite(v2.total())) << what;
  for (int i = 0; i < kNumLossTypes; ++i) EXPECT_EQ(v1.values[i], v2.values[i]) << what;
  EXPECT_TRUE(g1.root_pos == g2.root_pos && g1.root_exp_map == g2.root_exp_map &&
              g1.joint_dof == g2.joint_dof)
      << what;
  EXPECT_LT(culled.last_query_count(), full.last_query_count()) << what;
  if (seed == 0)
    std::cout << "  " << what << ": " << culled.last_query_count() << " of "
              << full.last_query_count() << " points queried\n";
}

std::unique_ptr<SignedDistance> sdf_on(const Terrain& terrain, const std::string& backend) {
  SdfOptions o;
  o.backend = backend;
  return make_signed_distance(terrain, o);
}

// The test heightfield as a closed mesh (steps) and an overhanging ledge.
std::vector<std::pair<std::string, TriangleMesh>> closed_test_meshes() {
  StructureOptions structure;
  structure.size_x = 3.0;
  structure.size_y = 3.0;
  return {{"steps", heightfield_to_mesh(testing::make_test_heightfield(), 1.0)},
          {"ledge", overhang_ledge_mesh(structure, 0.6, 0.2)}};
}

// Mesh backends get the sampled bound from the factory: culling must change nothing there
// either, over steps (the test heightfield as a closed mesh) and under an overhanging ledge.
TEST(MotionProblem, QueryCullingOnMeshBackendsChangesNothingButTheQueryCount) {
  const Model model = testing::make_test_model();
  const std::vector<std::pair<std::string, TriangleMesh>> meshes = closed_test_meshes();
  for (const auto& [mesh_name, mesh] : meshes) {
    const Terrain terrain = terrain_from_mesh(mesh);
    for (const std::string backend : {"embree", "mesh-exact"}) {
      const std::unique_ptr<SignedDistance> sdf = sdf_on(terrain, backend);
      ASSERT_NE(sdf->distance_bound(), nullptr) << backend;
      for (unsigned seed = 0; seed < 4; ++seed)
        expect_culling_changes_nothing(model, *sdf, seed,
                                       mesh_name + " " + backend + " " + std::to_string(seed));
    }
  }
}

}  // namespace
}  // namespace motionopt

namespace motionopt {
namespace {

// Closed meshes and scenes of analytic solids have 1-Lipschitz values, so culling keeps
// anchors between evaluations there too (and embree its closest-triangle hints). An open
// sheet's sign changes across its holes, away from its faces: a sampled bound broke there
// (culling with one changed CONTACT from 20.3 to inf); its own bound (balls proven outside by
// the winding number) must change nothing and still cull.
TEST(MotionProblem, QueryCullingAcrossLargeJumpsOnMeshesAndScenesChangesNothing) {
  std::vector<std::pair<std::string, TriangleMesh>> meshes = closed_test_meshes();
  meshes.emplace_back("sheet with holes", testing::damaged_meshes()[0].mesh);
  meshes.emplace_back("box missing a face", testing::damaged_meshes()[1].mesh);
  for (const auto& [mesh_name, mesh] : meshes) {
    const Terrain terrain = terrain_from_mesh(mesh);
    for (const std::string backend : {"embree", "mesh-exact"}) {
      const std::unique_ptr<SignedDistance> sdf = sdf_on(terrain, backend);
      const bool closed = mesh_name != "sheet with holes" && mesh_name != "box missing a face";
      EXPECT_EQ(sdf->exact(), closed) << mesh_name << " " << backend;
      ASSERT_NE(sdf->distance_bound(), nullptr) << mesh_name << " " << backend;
      expect_culling_changes_nothing_across_jumps(*sdf, mesh_name + " " + backend);
    }
  }
  const std::unique_ptr<SignedDistance> scene =
      sdf_on(terrain_from_solids(testing::far_floor_scene(0.2, true), "plane scene"), "primitives");
  EXPECT_TRUE(scene->exact());
  expect_culling_changes_nothing_across_jumps(*scene, "primitives scene");
}

// A cached grid read on its own (a .vdb terrain) has a bound too: culling changes nothing.
TEST(MotionProblem, QueryCullingOnACachedGridFileChangesNothing) {
  const std::string dir = testing::fresh_temp_dir("culling_grid_file");
  SdfOptions o;
  o.backend = "vdb";
  o.cache_dir = dir;
  make_signed_distance(terrain_from_mesh(closed_test_meshes()[0].second), o);
  Terrain grid;
  grid.grid_file = std::filesystem::directory_iterator(dir)->path().string();
  const std::unique_ptr<SignedDistance> sdf = sdf_on(grid, "vdb");
  ASSERT_NE(sdf->distance_bound(), nullptr);
  expect_culling_changes_nothing_across_jumps(*sdf, "grid file");
  std::filesystem::remove_all(dir);
}

// A scene's unbounded plane is a whole half-space on the primitives backend: culling must
// change nothing for a motion far from every other solid (the tessellated slab's box ends
// 8 m away), where a box-only bound said "outside" and CONTACT came out inf.
TEST(MotionProblem, QueryCullingUnderAnUnboundedScenePlaneChangesNothing) {
  SdfOptions o;
  o.backend = "primitives";
  const std::unique_ptr<SignedDistance> sdf = make_signed_distance(
      terrain_from_solids(testing::far_floor_scene(0.2, true), "plane scene"), o);
  ASSERT_NE(sdf->distance_bound(), nullptr);
  const Model model = testing::make_test_model();
  for (unsigned seed = 0; seed < 3; ++seed)
    expect_culling_changes_nothing(model, *sdf, seed, "far floor " + std::to_string(seed));
}

// With culling, point adjoints are folded only where a term can write them (queried points,
// constrained points, each body's first point) and zeroed as they are read, not refilled:
// every gradient must still equal an unculled problem's (which folds every point), across
// evaluations with and without gradients, with box, sphere and sole constraints.
TEST(MotionProblem, SparsePointAdjointFoldMatchesTheDenseOneAcrossEvaluations) {
  const Model model = testing::make_test_model();
  const HeightfieldSignedDistance sdf(testing::make_test_heightfield());
  const int T = 16;
  BodyConstraints constraints = testing::make_test_constraints(model, T);
  BodyConstraint sole;
  sole.start_frame = 2;
  sole.end_frame = 9;
  sole.sole_points = {5, 1, 3};  // any order: the fold sorts them
  sole.sole_targets = {Vec3(0.1, 0.0, 0.0), Vec3(0.2, 0.1, 0.0), Vec3(0.0, 0.2, 0.1)};
  sole.sole_radius = 0.01;
  constraints[model.require_body("foot")].push_back(sole);
  // Near the terrain most points are queried; 1 m above it few are, and the box rule's
  // constrained points are reached only through the constraint list.
  for (const double height : {0.2, 1.0}) {
    const MotionFrames source = testing::random_motion(model, T, 21, height, 0.1);
    MotionProblem culled(model, source, testing::make_test_body_points(model), &sdf, constraints,
                         LossWeights());
    MotionProblem full(model, source, testing::make_test_body_points(model), &sdf, constraints,
                       LossWeights());
    full.set_distance_bound(nullptr);
    for (unsigned step = 0; step < 8; ++step) {
      const MotionParams p =
          testing::perturbed(culled.source().params, 0.03 * (step % 3 + 1), step);
      MotionParams g1, g2;
      if (step % 2 == 1) culled.evaluate(p, nullptr);  // no adjoints written
      const LossValues v1 = culled.evaluate(p, &g1).losses;
      const LossValues v2 = full.evaluate(p, &g2).losses;
      ASSERT_GT(v1[LossType::kBodyConstraint], 0.0);
      ASSERT_GT(v1[LossType::kContact], 0.0);
      EXPECT_EQ(v1.total(), v2.total()) << step;
      EXPECT_TRUE(g1.root_pos == g2.root_pos && g1.root_exp_map == g2.root_exp_map &&
                  g1.joint_dof == g2.joint_dof)
          << "height " << height << " step " << step;
      EXPECT_LT(culled.last_query_count(), full.last_query_count());
    }
  }
}

}  // namespace
}  // namespace motionopt
