#include "experiments/app/example_scene.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "experiments/app/example_assets.h"
#include "geometry/heightfield_sdf.h"
#include "kinematics/forward_kinematics.h"
#include "kinematics/mjcf_loader.h"

namespace motionopt {
namespace {
namespace fs = std::filesystem;

Model example_model() {
  const fs::path dir = fs::temp_directory_path() / ("motionopt_example_model_" + std::to_string(::getpid()));
  fs::create_directories(dir / "meshes");
  std::ofstream(dir / "humanoid_example.xml") << example_mjcf_text();
  std::ofstream(dir / "meshes/head.obj") << example_head_mesh_text();
  return load_mjcf((dir / "humanoid_example.xml").string());
}

// Sole height of a foot body above the ground under it (box: 2.5 cm half height, 2.5 cm
// below the ankle).
double sole_gap(const BodyStates& s, int t, int foot) {
  const Vec3 centre = s.position(t, foot) + s.rotation(t, foot) * Vec3(0.05, 0, -0.025);
  return centre.z() - 0.025 - example_ground_height(centre.x());
}

TEST(ExampleSceneTest, ModelHasEveryGeomKind) {
  const Model model = example_model();
  EXPECT_EQ(model.num_bodies(), 15);
  EXPECT_EQ(model.num_dofs(), 28);
  std::set<GeomType> kinds;
  for (const Body& b : model.bodies())
    for (const Geom& g : b.geoms) kinds.insert(g.type);
  EXPECT_EQ(kinds.size(), 5u);
}

TEST(ExampleSceneTest, CleanWalkPlantsItsStanceFeetOnTheStairs) {
  const Model model = example_model();
  const MotionFrames clean = example_walk_motion(model, {1, false});
  BodyStates s;
  forward_kinematics(model, clean, s);
  const int feet[] = {model.require_body("right_foot"), model.require_body("left_foot")};
  int stance = 0;
  double lowest = 1.0;
  for (int t = 0; t + 1 < clean.num_frames(); ++t)
    for (int f : feet) {
      lowest = std::min(lowest, sole_gap(s, t, f));
      if (clean.contacts[t][f] > 0.5 && clean.contacts[t + 1][f] > 0.5) {
        ++stance;
        EXPECT_NEAR(sole_gap(s, t, f), 0.0, 1e-6) << t;
        EXPECT_LT((s.position(t + 1, f) - s.position(t, f)).norm(), 1e-6) << t;
      }
    }
  EXPECT_GT(stance, clean.num_frames() / 2);
  EXPECT_GT(lowest, -1e-6);  // no sole below the ground
  // It climbs: the last frames stand on the platform.
  EXPECT_NEAR(s.position(clean.num_frames() - 1, feet[0]).z(), 0.36 + 0.05, 1e-6);
}

TEST(ExampleSceneTest, PerturbedWalkPenetratesAndIsDeterministic) {
  const Model model = example_model();
  const MotionFrames a = example_walk_motion(model, {7, true});
  const MotionFrames b = example_walk_motion(model, {7, true});
  const MotionFrames c = example_walk_motion(model, {8, true});
  ASSERT_EQ(a.num_frames(), b.num_frames());
  bool differs = false;
  for (int t = 0; t < a.num_frames(); ++t) {
    EXPECT_EQ(a.root_pos[t], b.root_pos[t]);
    differs |= (a.root_pos[t] - c.root_pos[t]).norm() > 1e-4;
  }
  EXPECT_TRUE(differs);
  BodyStates s;
  forward_kinematics(model, a, s);
  const int foot = model.require_body("right_foot");
  double deepest = 0.0;
  for (int t = 0; t < a.num_frames(); ++t)
    if (a.contacts[t][foot] > 0.5) deepest = std::min(deepest, sole_gap(s, t, foot));
  EXPECT_LT(deepest, -0.02);
}

TEST(ExampleSceneTest, HeightfieldMatchesTheGroundProfile) {
  const Heightfield hf = example_heightfield();
  for (int i = 0; i < hf.nx; ++i)
    EXPECT_EQ(hf.height(i, hf.ny / 2), example_ground_height(hf.min_point.x() + i * hf.dx));
  EXPECT_EQ(example_ground_height(1.49), 0.0);
  EXPECT_NEAR(example_ground_height(1.51), 0.12, 1e-12);
  EXPECT_NEAR(example_ground_height(5.0), 0.36, 1e-12);
  const TriangleMesh mesh = example_overhang_mesh(hf);
  // The roof slab's 8 corners are the last vertices; its underside is 1.4 m over the platform.
  ASSERT_GE(mesh.vertices.size(), 8u);
  EXPECT_NEAR(mesh.vertices[mesh.vertices.size() - 8].z(), 0.36 + kExampleOverhangClearance, 1e-12);
}

}  // namespace
}  // namespace motionopt
