#include "optim/approx_body_constraints.h"

#include <algorithm>
#include <iostream>

#include "geometry/heightfield_sdf.h"
#include "geometry/terrain.h"
#include "kinematics/forward_kinematics.h"
#include "optim/resolved_constraints.h"
#include "optim_test_support.h"

namespace motionopt {
namespace {

TEST(ContactRuns, SplitsConsecutiveFramesAndDropsAFinalSingleFrameRun) {
  const std::vector<bool> f{false, true, true, false, true, false, false, true};
  using Runs = std::vector<std::pair<int, int>>;
  EXPECT_EQ(contact_runs(f, true), (Runs{{1, 2}, {4, 4}}));
  EXPECT_EQ(contact_runs(f, false), (Runs{{1, 2}, {4, 4}, {7, 7}}));
  EXPECT_EQ(contact_runs({true}, true), Runs{});
  EXPECT_EQ(contact_runs({true, true}, true), (Runs{{0, 1}}));
  EXPECT_EQ(contact_runs({false, false}, true), Runs{});
}

class ApproxConstraintsOnParcCases
    : public ::testing::TestWithParam<std::tuple<std::string, ConstraintProjection>> {};

// Same frame runs as PARC's constraints.json; points within 1 cm of PARC's. With the exact
// projection, a point PARC put on an internal column face (below the ground) is allowed to
// differ as long as ours is on the surface and PARC's is inside the solid.
TEST_P(ApproxConstraintsOnParcCases, SameRunsAndPointsWithinACentimetre) {
  const auto [name, projection] = GetParam();
  const testing::ParcCase c = testing::load_parc_case(name);
  const Terrain terrain = terrain_from_heightfield(c.heightfield);
  const HeightfieldSignedDistance sdf(c.heightfield);
  ApproxBodyConstraintOptions options;
  options.projection = projection;
  const BodyConstraints ours = compute_approx_body_constraints(c.input, c.model, terrain, options);
  const char* mode = projection == ConstraintProjection::kParcColumnSgd ? "parc-sgd" : "closest";
  ASSERT_EQ(ours.size(), c.constraints.size());
  int compared = 0, explained = 0;
  double worst = 0.0;
  for (size_t b = 0; b < ours.size(); ++b) {
    ASSERT_EQ(ours[b].size(), c.constraints[b].size()) << "body " << c.model.body(b).name;
    for (size_t k = 0; k < ours[b].size(); ++k) {
      EXPECT_EQ(ours[b][k].start_frame, c.constraints[b][k].start_frame);
      EXPECT_EQ(ours[b][k].end_frame, c.constraints[b][k].end_frame);
      const Vec3& theirs = c.constraints[b][k].point;
      const double d = (ours[b][k].point - theirs).norm();
      std::cout << "  " << name << " " << mode << " " << c.model.body(b).name << " frames "
                << ours[b][k].start_frame << ".." << ours[b][k].end_frame
                << ": distance to PARC's point " << d << " m\n";
      ++compared;
      if (d >= 0.01 && projection == ConstraintProjection::kClosestSurfacePoint &&
          std::abs(sdf.value(ours[b][k].point)) < 1e-6 && sdf.value(theirs) < -0.01) {
        std::cout << "    PARC's point is " << -sdf.value(theirs)
                  << " m inside the solid (internal column face); ours is on the surface\n";
        ++explained;
        continue;
      }
      EXPECT_LT(d, 0.01);
      worst = std::max(worst, d);
    }
  }
  EXPECT_GT(compared, 0);
  std::cout << "  " << name << " " << mode << ": " << compared << " constraints, worst distance "
            << worst << " m, " << explained << " explained by PARC's internal faces\n";
}

INSTANTIATE_TEST_SUITE_P(
    Cases, ApproxConstraintsOnParcCases,
    ::testing::Combine(::testing::Values("teaser", "sfu"),
                       ::testing::Values(ConstraintProjection::kClosestSurfacePoint,
                                         ConstraintProjection::kParcColumnSgd)));

// The sole rule: the test model's capsule thigh standing in for a mesh foot, its sphere hand
// keeping PARC's rule.
TEST(ApproxConstraintsSoleRule, SolePointsAreTheLowestAtTheMeanPoseWithTargetsOnTheSurface) {
  const Model model = testing::make_test_model();
  const BodyPoints points = testing::make_test_body_points(model);
  const Heightfield hf = testing::make_test_heightfield();
  const Terrain terrain = terrain_from_heightfield(hf);
  const HeightfieldSignedDistance sdf(hf);
  MotionFrames motion = testing::random_motion(model, 16, 3);
  const int thigh = model.require_body("thigh"), hand = model.require_body("hand");
  for (int t = 0; t < 16; ++t) {  // two stances of the thigh, one of the hand
    motion.contacts[t][thigh] = (t < 6 || t > 9) ? 1.0 : 0.0;
    motion.contacts[t][hand] = (t >= 3 && t < 8) ? 1.0 : 0.0;
  }
  ApproxBodyConstraintOptions options;
  options.feet = {"thigh"};
  options.hands = {"hand"};
  options.body_points = &points;
  options.sole_height = 0.05;
  options.sole_radius = 0.01;
  const BodyConstraints constraints = compute_approx_body_constraints(motion, model, terrain, options);
  ASSERT_EQ(constraints[thigh].size(), 2u);
  ASSERT_FALSE(constraints[hand].empty());
  for (const BodyConstraint& c : constraints[thigh]) {
    ASSERT_FALSE(c.sole_points.empty());
    ASSERT_EQ(c.sole_points.size(), c.sole_targets.size());
    EXPECT_EQ(c.sole_radius, 0.01);
    // On the surface, raised by at most the sole height (the point's height in the sole).
    for (const Vec3& y : c.sole_targets) {
      EXPECT_GE(sdf.value(y), -1e-9);
      EXPECT_LE(sdf.value(y), 0.05 + 1e-9);
    }
  }
  for (const BodyConstraint& c : constraints[hand]) EXPECT_TRUE(c.sole_points.empty());

  // Resolved: the thigh's as sole rules, the hand's as PARC's sphere; nothing unruled.
  const BodyPointLayout layout = make_body_point_layout(points, model.num_bodies());
  const ResolvedConstraints resolved = resolve_body_constraints(model, constraints, layout, 16);
  EXPECT_TRUE(resolved.unruled_bodies.empty());
  for (const ResolvedConstraint& r : resolved.entries)
    EXPECT_EQ(r.kind, r.body == thigh ? ResolvedConstraint::Kind::kSole
                                      : ResolvedConstraint::Kind::kSphere);
  // Without body points the thigh's constraints carry no sole and no rule reads them.
  options.body_points = nullptr;
  const BodyConstraints plain = compute_approx_body_constraints(motion, model, terrain, options);
  EXPECT_EQ(resolve_body_constraints(model, plain, layout, 16).unruled_bodies,
            std::vector<int>{thigh});
}

TEST(ApproxConstraintsSoleRule, SoleIsTheLowestPointsOfAStandingBody) {
  // One pose held for 6 frames: the sole is exactly the points within sole_height of the
  // lowest, in the body frame rotated by the pose.
  const Model model = testing::make_test_model();
  BodyPoints points = testing::make_test_body_points(model);
  points[model.require_body("thigh")] = testing::make_test_body_points(model, 9)[2];  // 24 points
  const Terrain terrain = terrain_from_heightfield(testing::make_test_heightfield());
  MotionFrames motion = testing::random_motion(model, 6, 4);
  for (int t = 1; t < 6; ++t) {
    motion.root_pos[t] = motion.root_pos[0];
    motion.root_rot[t] = motion.root_rot[0];
    motion.joint_rot[t] = motion.joint_rot[0];
  }
  const int thigh = model.require_body("thigh");
  for (int t = 0; t < 6; ++t) motion.contacts[t][thigh] = 1.0;
  ApproxBodyConstraintOptions options;
  options.feet = {"thigh"};
  options.hands = {};
  options.body_points = &points;
  options.sole_height = 0.03;
  const BodyConstraints constraints = compute_approx_body_constraints(motion, model, terrain, options);
  ASSERT_EQ(constraints[thigh].size(), 1u);
  BodyStates states;
  forward_kinematics(model, motion, states);
  std::vector<double> z;
  for (const Vec3& p : points[thigh]) z.push_back((states.rotation(0, thigh) * p + states.position(0, thigh)).z());
  const double lowest = *std::min_element(z.begin(), z.end());
  std::vector<int> expected;
  for (int i = 0; i < static_cast<int>(z.size()); ++i)
    if (z[i] <= lowest + 0.03) expected.push_back(i);
  EXPECT_EQ(constraints[thigh][0].sole_points, expected);
  EXPECT_GT(expected.size(), 1u);
}

}  // namespace
}  // namespace motionopt
