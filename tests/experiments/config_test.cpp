#include "experiments/app/config.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "experiments/app/usage_error.h"

namespace motionopt {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    load_config_from_string(yaml, "cfg.yaml");
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigTest, ParcMotionOptYamlLoadsWithItsValues) {
  const Config c =
      load_config(std::string(MOTIONOPT_SOURCE_DIR) + "/experiments/configs/parc_motion_opt.yaml");
  EXPECT_EQ(c.num_iters, 1000);
  EXPECT_EQ(c.frame_stride, 4);
  EXPECT_DOUBLE_EQ(c.weights.w_root_rot, 10.0);
  EXPECT_DOUBLE_EQ(c.weights.w_contact, 0.0);
  EXPECT_TRUE(c.use_wandb);
  EXPECT_EQ(c.char_model, "parc/data/assets/humanoid.xml");
  EXPECT_EQ(c.char_point_samples.box_dim_x, 2);
  EXPECT_EQ(c.char_point_samples.capsule_num_cylinder_slices, 1);
  // device and make_looping are accepted with a note each.
  ASSERT_EQ(c.notes.size(), 2u);
  EXPECT_NE(c.notes[0].find("device"), std::string::npos);
}

TEST(ConfigTest, EmptyTextGivesDefaults) {
  const Config c = load_config_from_string("", "empty.yaml");
  const Config defaults;
  EXPECT_EQ(c.num_iters, defaults.num_iters);
  EXPECT_EQ(c.terrain.backend, "auto");
}

TEST(ConfigTest, UnknownKeySuggestsNearest) {
  const std::string e = error_of("num_iter: 5\n");
  EXPECT_NE(e.find("cfg.yaml:1: num_iter: unknown key"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'num_iters'"), std::string::npos) << e;
}

TEST(ConfigTest, UnknownNestedKeySuggestsDottedName) {
  const std::string e = error_of("terrain:\n  backnd: vdb\n");
  EXPECT_NE(e.find("cfg.yaml:2: terrain.backnd"), std::string::npos) << e;
  EXPECT_NE(e.find("terrain.backend"), std::string::npos) << e;
}

TEST(ConfigTest, NestedKeyAtTopLevelPointsToItsSection) {
  const std::string e = error_of("box_dim_x: 3\n");
  EXPECT_NE(e.find("char_point_samples.box_dim_x"), std::string::npos) << e;
}

TEST(ConfigTest, WrongTypesNameKeyLineAndExpectation) {
  EXPECT_NE(error_of("w_jerk: 1\nnum_iters: many\n").find("cfg.yaml:2: num_iters: expected an "
                                                          "integer, got 'many'"),
            std::string::npos);
  EXPECT_NE(error_of("num_iters: 2.5\n").find("expected an integer"), std::string::npos);
  EXPECT_NE(error_of("step_size: [1, 2]\n").find("expected a number, got a list"),
            std::string::npos);
  EXPECT_NE(error_of("use_wandb: perhaps\n").find("expected true or false"), std::string::npos);
  EXPECT_NE(error_of("terrain: 3\n").find("expected a mapping"), std::string::npos);
}

TEST(ConfigTest, RangeAndBackendChecks) {
  EXPECT_NE(error_of("frame_stride: 0\n").find("frame_stride: expected a value >= 1"),
            std::string::npos);
  const std::string e = error_of("terrain: {backend: vbd}\n");
  EXPECT_NE(e.find("unknown backend 'vbd'"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'vdb'"), std::string::npos) << e;
  EXPECT_NE(e.find("(expected auto, heightfield, vdb, mesh-exact, embree or primitives"), std::string::npos)
      << e;
  const std::string p = error_of("body_constraint_projection: prac\n");
  EXPECT_NE(p.find("body_constraint_projection: unknown projection 'prac' (expected closest or "
                   "parc; did you mean 'parc'?)"),
            std::string::npos)
      << p;
  EXPECT_EQ(load_config_from_string("body_constraint_projection: parc\n", "cfg.yaml")
                .body_constraint_projection,
            "parc");
  EXPECT_NE(error_of("char_point_samples: {mesh_points_per_m2: -1}\n")
                .find("char_point_samples.mesh_points_per_m2: expected a value >= 0"),
            std::string::npos);
}

TEST(ConfigTest, BadYamlGivesLineAndColumn) {
  const std::string e = error_of("num_iters: [1,\n");
  EXPECT_EQ(e.rfind("cfg.yaml:", 0), 0u) << e;
  EXPECT_NE(e.find("bad YAML"), std::string::npos) << e;
}

TEST(ConfigTest, OverridesSetTopLevelAndNestedKeys) {
  Config c = load_config_from_string("num_iters: 10\n", "cfg.yaml");
  apply_config_override("num_iters=3", c);
  apply_config_override("terrain.backend=vdb", c);
  apply_config_override("char_point_samples.box_dim_y=4", c);
  apply_config_override("exp_name=run 1", c);
  EXPECT_EQ(c.num_iters, 3);
  EXPECT_EQ(c.terrain.backend, "vdb");
  EXPECT_EQ(c.char_point_samples.box_dim_y, 4);
  EXPECT_EQ(c.exp_name, "run 1");
}

TEST(ConfigTest, BadOverridesAreUsageErrors) {
  Config c;
  EXPECT_THROW(apply_config_override("num_iters", c), UsageError);
  EXPECT_THROW(apply_config_override("num_iters=x", c), UsageError);
  EXPECT_THROW(apply_config_override("frame_stride=0", c), UsageError);
  try {
    apply_config_override("stepsize=0.1", c);
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("step_size"), std::string::npos) << e.what();
  }
}

TEST(ConfigTest, KnownKeysCoverParcSamplingKeys) {
  const auto keys = known_config_keys();
  for (const char* k : {"char_point_samples.sphere_num_subdivisions",
                        "char_point_samples.capsule_num_sphere_subdivisions", "w_body_constraints",
                        "auto_compute_body_constraints", "terrain.voxel_size", "seed"})
    EXPECT_NE(std::find(keys.begin(), keys.end(), k), keys.end()) << k;
}

TEST(ConfigTest, TerrainFarFieldKeysAreReadAndChecked) {
  EXPECT_EQ(Config{}.terrain.far_field, "exact");
  const Config c = load_config_from_string(
      "terrain:\n  far_field: coarse\n  far_voxel_size: 0.25\n  far_exterior_band: 1.2\n",
      "cfg.yaml");
  EXPECT_EQ(c.terrain.far_field, "coarse");
  EXPECT_DOUBLE_EQ(c.terrain.far_voxel_size, 0.25);
  EXPECT_DOUBLE_EQ(c.terrain.far_exterior_band, 1.2);
  std::string e = error_of("terrain:\n  far_field: corse\n");
  EXPECT_NE(e.find("terrain.far_field"), std::string::npos) << e;
  EXPECT_NE(e.find("expected exact or coarse"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'coarse'"), std::string::npos) << e;
  e = error_of("terrain:\n  far_voxel_size: 0\n");
  EXPECT_NE(e.find("terrain.far_voxel_size"), std::string::npos) << e;
  const auto keys = known_config_keys();
  for (const char* k : {"terrain.far_field", "terrain.far_voxel_size", "terrain.far_exterior_band"})
    EXPECT_NE(std::find(keys.begin(), keys.end(), k), keys.end()) << k;
}

TEST(ConfigTest, RobotKeysGeomsJointLimitsSolesAndSkin) {
  const Config d;
  EXPECT_EQ(d.char_point_samples.geoms, "collision");
  EXPECT_EQ(d.weights.w_joint_limits, 0.0);
  EXPECT_EQ(d.body_constraint_sole_radius, 0.02);
  const Config c = load_config_from_string(
      "w_joint_limits: 50\nbody_constraint_sole_radius: 0.01\nbody_constraint_sole_height: 0.03\n"
      "char_point_samples:\n  geoms: all\n  geom_groups: [0, 3]\n  skin: figure.glb\n"
      "  skin_body_map: {LeftLeg: left_leg, Spine: torso}\n  skin_y_up: false\n",
      "cfg.yaml");
  EXPECT_EQ(c.weights.w_joint_limits, 50.0);
  EXPECT_EQ(c.body_constraint_sole_radius, 0.01);
  EXPECT_EQ(c.body_constraint_sole_height, 0.03);
  EXPECT_EQ(c.char_point_samples.geoms, "all");
  EXPECT_EQ(c.char_point_samples.geom_groups, (std::vector<int>{0, 3}));
  EXPECT_EQ(c.skin_file, "figure.glb");
  EXPECT_EQ(c.skin_body_map.at("LeftLeg"), "left_leg");
  EXPECT_EQ(c.skin_body_map.size(), 2u);
  EXPECT_FALSE(c.skin_y_up);
  std::string e = error_of("char_point_samples:\n  geoms: visuals\n");
  EXPECT_NE(e.find("char_point_samples.geoms"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'visual'"), std::string::npos) << e;
  e = error_of("char_point_samples:\n  geom_groups: 3\n");
  EXPECT_NE(e.find("a list of integers"), std::string::npos) << e;
  e = error_of("char_point_samples:\n  skin_body_map: [a, b]\n");
  EXPECT_NE(e.find("a mapping of names to names"), std::string::npos) << e;
  e = error_of("w_joint_limits: -1\n");
  EXPECT_NE(e.find("w_joint_limits"), std::string::npos) << e;
}

TEST(ConfigTest, ContactModelKeysAreReadAndChecked) {
  EXPECT_EQ(Config{}.contact_model, "parc");  // PARC's model unless asked
  const Config c = load_config_from_string(
      "contact_model: plant\nw_plant: 500\nplant_target: step\nplant_blend_frames: 3\n"
      "plant_huber_scale: 0.01\ncontact_gap_fill: 1\nmin_contact_run: 2\n",
      "cfg.yaml");
  EXPECT_EQ(c.contact_model, "plant");
  EXPECT_DOUBLE_EQ(c.weights.w_plant, 500.0);
  EXPECT_EQ(c.plant_target, "step");
  EXPECT_EQ(c.plant_blend_frames, 3);
  EXPECT_DOUBLE_EQ(c.plant_huber_scale, 0.01);
  EXPECT_EQ(c.contact_gap_fill, 1);
  EXPECT_EQ(c.min_contact_run, 2);
  std::string e = error_of("contact_model: plnt\n");
  EXPECT_NE(e.find("expected parc or plant"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'plant'"), std::string::npos) << e;
  e = error_of("min_contact_run: 0\n");
  EXPECT_NE(e.find("min_contact_run"), std::string::npos) << e;
  e = error_of("w_plant: -1\n");
  EXPECT_NE(e.find("w_plant"), std::string::npos) << e;
}

TEST(ConfigTest, MissingFileIsUsageError) {
  EXPECT_THROW(load_config("/nonexistent/cfg.yaml"), UsageError);
}

}  // namespace
}  // namespace motionopt
