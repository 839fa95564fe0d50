#include "kinematics/model.h"

#include <gtest/gtest.h>

#include <functional>

namespace motionopt {
namespace {

// root -> a (hinge) -> b (spherical); root -> c (fixed).
ModelSpec small_spec() {
  ModelSpec spec;
  spec.name = "small";
  spec.source_file = "small.xml";
  Body root, a, b, c;
  root.name = "root";
  root.joint = JointType::kRoot;
  a.name = "a";
  a.parent = 0;
  a.joint = JointType::kHinge;
  a.hinge_axis = Vec3::UnitY();
  a.local_pos = Vec3(0, 0, 1);
  b.name = "b";
  b.parent = 1;
  b.joint = JointType::kSpherical;
  c.name = "c";
  c.parent = 0;
  c.joint = JointType::kFixed;
  spec.bodies = {root, a, b, c};
  assign_dof_layout(spec);
  return spec;
}

TEST(Model, CompilesASpecBuiltInCode) {
  const Model model(small_spec());
  EXPECT_EQ(model.num_bodies(), 4);
  EXPECT_EQ(model.num_dofs(), 4);
  EXPECT_EQ(model.body(1).dof_offset, 0);
  EXPECT_EQ(model.body(2).dof_offset, 1);
  EXPECT_EQ(model.body(2).num_dofs, 3);
  EXPECT_EQ(model.body(3).dof_offset, 4);
  EXPECT_EQ(model.body_index("b"), 2);
  EXPECT_EQ(model.body_index("zz"), -1);
  EXPECT_EQ(model.require_body("c"), 3);
  EXPECT_EQ(model.contact_body_indices(), (std::vector<int>{0, 1, 2, 3}));
  ASSERT_EQ(model.links().size(), 4u);
  EXPECT_EQ(model.links()[2].parent, 1);
  EXPECT_EQ(model.links()[1].local_pos, Vec3(0, 0, 1));
  EXPECT_EQ(model.links()[1].hinge_axis, Vec3::UnitY());
}

TEST(Model, RequireBodyNamesTheMissingBody) {
  const Model model(small_spec());
  try {
    model.require_body("left_foot");
    FAIL();
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("'left_foot'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("small.xml"), std::string::npos) << e.what();
  }
}

TEST(Model, ContactBodiesByName) {
  ModelSpec spec = small_spec();
  spec.contact_bodies = {"c", "a"};
  EXPECT_EQ(Model(spec).contact_body_indices(), (std::vector<int>{3, 1}));
}

struct BrokenSpec {
  const char* label;
  std::function<void(ModelSpec&)> edit;
  std::vector<std::string> expected;
};

class BrokenSpecTest : public ::testing::TestWithParam<BrokenSpec> {};

TEST_P(BrokenSpecTest, IsRejectedWithBodyAndField) {
  ModelSpec spec = small_spec();
  GetParam().edit(spec);
  try {
    Model model(spec);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    for (const std::string& part : GetParam().expected)
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos)
          << part << " not in " << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Table, BrokenSpecTest,
    ::testing::Values(
        BrokenSpec{
            "duplicate_name", [](ModelSpec& s) { s.bodies[3].name = "a"; }, {"'a'", "duplicate"}},
        BrokenSpec{
            "empty_name", [](ModelSpec& s) { s.bodies[2].name.clear(); }, {"body 2", "name"}},
        BrokenSpec{
            "child_before_parent", [](ModelSpec& s) { s.bodies[1].parent = 2; }, {"'a'", "parent"}},
        BrokenSpec{
            "root_with_parent", [](ModelSpec& s) { s.bodies[0].parent = 0; }, {"'root'", "parent"}},
        BrokenSpec{"root_joint_below",
                   [](ModelSpec& s) { s.bodies[3].joint = JointType::kRoot; },
                   {"'c'", "joint"}},
        BrokenSpec{"wrong_dof_offset",
                   [](ModelSpec& s) { s.bodies[2].dof_offset = 0; },
                   {"'b'", "dof_offset", "expected 1"}},
        BrokenSpec{"wrong_dof_count",
                   [](ModelSpec& s) { s.bodies[1].num_dofs = 3; },
                   {"'a'", "num_dofs", "expected 1"}},
        BrokenSpec{"non_unit_axis",
                   [](ModelSpec& s) { s.bodies[1].hinge_axis = Vec3(0, 2, 0); },
                   {"'a'", "hinge_axis"}},
        BrokenSpec{"non_unit_rotation",
                   [](ModelSpec& s) { s.bodies[2].local_rot = Quat(2, 0, 0, 0); },
                   {"'b'", "local_rot"}},
        BrokenSpec{"unknown_contact_body",
                   [](ModelSpec& s) { s.contact_bodies = {"tail"}; },
                   {"contact_bodies", "'tail'"}},
        BrokenSpec{
            "no_bodies", [](ModelSpec& s) { s.bodies.clear(); }, {"small.xml", "no bodies"}}),
    [](const ::testing::TestParamInfo<BrokenSpec>& info) { return std::string(info.param.label); });

}  // namespace
}  // namespace motionopt
