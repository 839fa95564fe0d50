#include "optim/approx_body_constraints.h"

#include <iostream>

#include "geometry/heightfield_sdf.h"
#include "geometry/terrain.h"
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

}  // namespace
}  // namespace motionopt
