// Skating metrics on hand-made motions over a flat plane, computed by hand.
#include "experiments/app/motion_metrics.h"

#include <gtest/gtest.h>

#include <memory>

#include "geometry/heightfield_sdf.h"
#include "geometry/sdf_factory.h"
#include "geometry/terrain.h"
#include "tests/optim/optim_test_support.h"

namespace motionopt {
namespace {

// phi = z.
class FlatGround : public SignedDistance {
 public:
  void query(const Vec3* p, std::size_t n, double* v, Vec3* g) const override {
    for (std::size_t i = 0; i < n; ++i) {
      v[i] = p[i].z();
      if (g) g[i] = Vec3::UnitZ();
    }
  }
  std::string name() const override { return "flat"; }
  std::size_t memory_bytes() const override { return 0; }
};

// A root "pelvis" (no points) with a fixed "left_foot" child: the foot's points follow the
// root's translation exactly.
Model foot_model() {
  ModelSpec spec;
  Body root;
  root.name = "pelvis";
  root.parent = -1;
  root.joint = JointType::kRoot;
  Body foot;
  foot.name = "left_foot";
  foot.parent = 0;
  foot.joint = JointType::kFixed;
  spec.bodies = {root, foot};
  assign_dof_layout(spec);
  return Model(spec);
}

MotionFrames walk(const std::vector<Vec3>& root, const std::vector<double>& foot_contact) {
  MotionFrames m;
  m.fps = 30.0;
  m.root_pos = root;
  m.root_rot.assign(root.size(), Quat::Identity());
  m.joint_rot.assign(root.size(), {Quat::Identity()});
  for (double c : foot_contact) m.contacts.push_back({0.0, c});
  return m;
}

const BodyPoints kPoints = {{}, {Vec3(0.1, 0, 0), Vec3(-0.1, 0, 0), Vec3(0, 0, 0.2)}};

TEST(SkateMetrics, LabelledAndHeightOnlyByHand) {
  // Foot points at z = 0.01 (two sole points) and 0.21 (above 5 cm: never a contact point).
  // Steps in x: 3 mm, 1 mm, 10 mm (lifted to 0.08 at frame 3), 2 mm.
  const std::vector<Vec3> root = {Vec3(0, 0, 0.01), Vec3(0.003, 0, 0.01), Vec3(0.004, 0, 0.01),
                                  Vec3(0.014, 0, 0.08), Vec3(0.016, 0, 0.08)};
  const MotionFrames m = walk(root, {1, 1, 1, 1, 0});
  const ContactMetrics r = contact_metrics(foot_model(), m, kPoints, FlatGround());
  // Labelled pairs (0,1) (1,2) (2,3); in (2,3) no point is within 5 cm at frame 3, so the
  // step is the closest point's: 10 mm, and it does not count as a near skating step.
  EXPECT_EQ(r.skate.pairs, 3);
  EXPECT_NEAR(r.skate.distance_m, 0.003 + 0.001 + 0.010, 1e-12);
  EXPECT_NEAR(r.skate.max_speed_m_per_s, 0.010 * 30.0, 1e-10);
  EXPECT_NEAR(r.skate.ratio, 1.0 / 3.0, 1e-12);  // only (0,1): 3 mm > 2.5 mm
  // Height only: pairs with a point within 5 cm at both frames: (0,1), (1,2).
  EXPECT_EQ(r.height_skate.pairs, 2);
  EXPECT_NEAR(r.height_skate.distance_m, 0.004, 1e-12);
  EXPECT_NEAR(r.height_skate.max_speed_m_per_s, 0.003 * 30.0, 1e-10);
  EXPECT_NEAR(r.height_skate.ratio, 0.5, 1e-12);
}

TEST(SkateMetrics, APlantedFootDoesNotSkateAndAStepIsHorizontalOnly) {
  // Still in x, sinking 4 mm per frame: vertical motion is not skating.
  const std::vector<Vec3> root = {Vec3(1, 2, 0.03), Vec3(1, 2, 0.026), Vec3(1, 2, 0.022)};
  const ContactMetrics r =
      contact_metrics(foot_model(), walk(root, {1, 1, 1}), kPoints, FlatGround());
  EXPECT_EQ(r.skate.pairs, 2);
  EXPECT_EQ(r.skate.distance_m, 0.0);
  EXPECT_EQ(r.skate.ratio, 0.0);
  EXPECT_EQ(r.height_skate.pairs, 2);
  EXPECT_EQ(r.height_skate.distance_m, 0.0);
}

TEST(SkateMetrics, MotionWithoutLabelsIsJudgedByHeight) {
  const std::vector<Vec3> root = {Vec3(0, 0, 0.0), Vec3(0.003, 0.004, 0.0)};
  MotionFrames m = walk(root, {0, 0});
  m.contacts.clear();
  const ContactMetrics r = contact_metrics(foot_model(), m, kPoints, FlatGround());
  EXPECT_EQ(r.skate.pairs, 0);
  EXPECT_EQ(r.skate.ratio, 0.0);
  EXPECT_EQ(r.height_skate.pairs, 1);
  EXPECT_NEAR(r.height_skate.distance_m, 0.005, 1e-12);
  EXPECT_NEAR(r.height_skate.ratio, 1.0, 1e-12);
  const std::vector<std::vector<double>> steps = foot_steps(foot_model(), m, kPoints, FlatGround());
  ASSERT_EQ(steps.size(), 1u);
  ASSERT_EQ(steps[0].size(), 1u);
  EXPECT_NEAR(steps[0][0], 0.005, 1e-12);
}

// The same backend with no distance bound: every point is queried.
class Unbounded : public SignedDistance {
 public:
  explicit Unbounded(const SignedDistance& inner) : inner_(inner) {}
  void query(const Vec3* p, std::size_t n, double* v, Vec3* g) const override {
    inner_.query(p, n, v, g);
  }
  std::string name() const override { return inner_.name(); }
  std::size_t memory_bytes() const override { return inner_.memory_bytes(); }
  bool exact() const override { return inner_.exact(); }

 private:
  const SignedDistance& inner_;
};

void expect_same_bits(const SkateMetrics& a, const SkateMetrics& b) {
  EXPECT_EQ(a.distance_m, b.distance_m);
  EXPECT_EQ(a.max_speed_m_per_s, b.max_speed_m_per_s);
  EXPECT_EQ(a.ratio, b.ratio);
  EXPECT_EQ(a.pairs, b.pairs);
}

void expect_same_bits(const ContactMetrics& a, const ContactMetrics& b) {
  EXPECT_EQ(a.max_penetration_m, b.max_penetration_m);
  EXPECT_EQ(a.mean_penetration_m, b.mean_penetration_m);
  EXPECT_EQ(a.foot_sliding_m, b.foot_sliding_m);
  EXPECT_EQ(a.contact_distance_m, b.contact_distance_m);
  EXPECT_EQ(a.contact_frames, b.contact_frames);
  expect_same_bits(a.skate, b.skate);
  expect_same_bits(a.height_skate, b.height_skate);
}

// Points the bound proves unread are not queried; the metrics keep every bit. PARC's cases:
// its humanoid on its terrains, lowered 3 cm, raised 4 cm, and knee-deep.
TEST(ContactMetricsBounded, SkipsUnreadPointsWithTheSameBits) {
  for (const char* name : {"teaser", "sfu"}) {
    const testing::ParcCase c = testing::load_parc_case(name);
    const HeightfieldSignedDistance terrain(c.heightfield);
    ASSERT_NE(terrain.distance_bound(), nullptr);
    for (const double dz : {0.0, -0.03, 0.04, -0.4}) {
      SCOPED_TRACE(std::string(name) + " dz " + std::to_string(dz));
      MotionFrames m = c.input;
      for (Vec3& p : m.root_pos) p.z() += dz;
      const ContactMetrics bounded = contact_metrics(c.model, m, c.body_points, terrain);
      expect_same_bits(bounded, contact_metrics(c.model, m, c.body_points, Unbounded(terrain)));
      EXPECT_GT(bounded.contact_frames, 0);
      const auto steps = foot_steps(c.model, m, c.body_points, terrain);
      EXPECT_EQ(steps, foot_steps(c.model, m, c.body_points, Unbounded(terrain)));
    }
  }
}

void random_steps_keep_their_bits(const Model& model, const BodyPoints& points,
                                  const SignedDistance& steps, const std::string& what) {
  SCOPED_TRACE(what);
  for (unsigned seed = 1; seed <= 6; ++seed) {
    MotionFrames m = testing::random_motion(model, 20, seed);
    if (seed > 3) m.contacts.clear();
    if (seed > 4) {  // upside down, pelvis and arm lowest: a body without closest points is deepest
      for (Quat& q : m.root_rot) q = Quat(Eigen::AngleAxisd(M_PI, Vec3::UnitX())) * q;
      for (Vec3& p : m.root_pos) p.z() = 0.5 + 0.1 * (seed - 5);
    }
    const ContactMetrics bounded = contact_metrics(model, m, points, steps);
    expect_same_bits(bounded, contact_metrics(model, m, points, Unbounded(steps)));
    EXPECT_GT(bounded.max_penetration_m, 0.0);
  }
}

// Random motions over random steps, labelled and not (then only the foot's and hand's closest
// points count), and upside down; the steps as a heightfield and as a mesh (exact backends).
TEST(ContactMetricsBounded, RandomStepsOnEveryExactBackend) {
  const Model model = testing::make_test_model();
  const BodyPoints points = testing::make_test_body_points(model);
  const Terrain terrain = terrain_from_heightfield(testing::make_test_heightfield());
  for (const char* backend : {"heightfield", "embree", "mesh-exact"}) {
    SdfOptions options;
    options.backend = backend;
    const std::unique_ptr<SignedDistance> sdf = make_signed_distance(terrain, options);
    ASSERT_TRUE(sdf->exact() && sdf->distance_bound()) << backend;
    random_steps_keep_their_bits(model, points, *sdf, backend);
  }
}

}  // namespace
}  // namespace motionopt
