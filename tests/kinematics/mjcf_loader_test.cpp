#include "kinematics/mjcf_loader.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "parc_case.h"

namespace motionopt {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// A model whose root (with a free joint) holds `inside`; `head` goes before <worldbody>.
std::string mjcf(const std::string& inside, const std::string& head = "") {
  return "<mujoco model=\"m\">" + head + "<worldbody><body name=\"root\"><freejoint/>" + inside +
         "</body></worldbody></mujoco>";
}

ModelSpec parse(const std::string& xml, const std::string& base_dir = ".") {
  return parse_mjcf_string(xml, "test.xml", base_dir);
}

double rotation_error(const Quat& a, const Quat& b) { return a.angularDistance(b); }

TEST(MjcfLoader, LoadsParcHumanoid) {
  const Model model = load_mjcf(testing::humanoid_path());
  const nlohmann::json reference =
      testing::read_json(testing::shared_dir() + "/parc/cases/sfu/reference.json");
  ASSERT_EQ(model.num_bodies(), 15);
  EXPECT_EQ(model.num_dofs(), 28);
  EXPECT_EQ(model.name(), "humanoid");
  for (int b = 0; b < model.num_bodies(); ++b)
    EXPECT_EQ(model.body(b).name, reference["body_names"][b].get<std::string>());

  const Body& pelvis = model.body(0);
  EXPECT_EQ(pelvis.joint, JointType::kRoot);
  ASSERT_EQ(pelvis.geoms.size(), 2u);
  EXPECT_EQ(pelvis.geoms[1].type, GeomType::kSphere);
  EXPECT_DOUBLE_EQ(pelvis.geoms[1].size[0], 0.07);
  EXPECT_EQ(pelvis.geoms[1].pos, Vec3(0, 0, 0.205));

  const Body& torso = model.body(model.require_body("torso"));
  EXPECT_EQ(torso.parent, 0);
  EXPECT_EQ(torso.joint, JointType::kSpherical);
  EXPECT_EQ(torso.dof_offset, 0);
  EXPECT_EQ(torso.num_dofs, 3);
  EXPECT_EQ(torso.local_pos, Vec3(0, 0, 0.236151));
  ASSERT_EQ(torso.limits.lower.size(), 3u);
  EXPECT_NEAR(torso.limits.lower[0], -60 * kDeg, 1e-15);
  EXPECT_NEAR(torso.limits.upper[1], 90 * kDeg, 1e-15);
  EXPECT_NEAR(torso.limits.lower[2], -70 * kDeg, 1e-15);
  // The clavicles have no type: childclass "body" makes them capsules (fromto).
  ASSERT_EQ(torso.geoms.size(), 3u);
  const Geom& clavicle = torso.geoms[1];
  EXPECT_EQ(clavicle.name, "right_clavicle");
  EXPECT_EQ(clavicle.type, GeomType::kCapsule);
  const Vec3 a(-0.0060125, -0.0457775, 0.2287955), b(-0.016835, -0.128177, 0.2376182);
  EXPECT_LT((clavicle.pos - 0.5 * (a + b)).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(clavicle.size[0], 0.045);
  EXPECT_NEAR(clavicle.size[1], 0.5 * (b - a).norm(), 1e-15);
  EXPECT_LT((clavicle.quat * Vec3::UnitZ() - (b - a).normalized()).norm(), 1e-12);

  // A segment pointing down -z (anti-parallel to the capsule axis) still maps z onto it.
  const Geom& thigh = model.body(model.require_body("right_thigh")).geoms[0];
  EXPECT_LT((thigh.quat * Vec3::UnitZ() - Vec3(0, 0, -1)).norm(), 1e-12);
  EXPECT_NEAR(thigh.size[1], 0.16, 1e-15);
  EXPECT_LT((thigh.pos - Vec3(0, 0, -0.2)).norm(), 1e-15);
  EXPECT_NEAR(thigh.quat.norm(), 1.0, 1e-15);

  const Body& elbow = model.body(model.require_body("left_lower_arm"));
  EXPECT_EQ(elbow.joint, JointType::kHinge);
  EXPECT_EQ(elbow.num_dofs, 1);
  EXPECT_EQ(elbow.hinge_axis, Vec3::UnitZ());
  EXPECT_NEAR(elbow.limits.lower[0], -160 * kDeg, 1e-15);
  EXPECT_EQ(elbow.limits.upper[0], 0.0);

  const Body& hand = model.body(model.require_body("right_hand"));
  EXPECT_EQ(hand.joint, JointType::kFixed);
  EXPECT_EQ(hand.num_dofs, 0);

  const Body& foot = model.body(model.require_body("right_foot"));
  ASSERT_EQ(foot.geoms.size(), 1u);
  EXPECT_EQ(foot.geoms[0].type, GeomType::kBox);
  EXPECT_EQ(foot.geoms[0].size, Vec3(0.0885, 0.045, 0.0275));
  EXPECT_EQ(foot.geoms[0].pos, Vec3(0.045, 0, -0.0225));
  // No contact bodies named: every body may touch.
  EXPECT_EQ(model.contact_body_indices().size(), 15u);
  // Dof layout: depth-first, MimicKit's order (abdomen 3, neck 3, right shoulder 3, ...).
  EXPECT_EQ(model.body(model.require_body("head")).dof_offset, 3);
  EXPECT_EQ(model.body(model.require_body("right_upper_arm")).dof_offset, 6);
  EXPECT_EQ(model.body(model.require_body("right_lower_arm")).dof_offset, 9);
  EXPECT_EQ(model.body(model.require_body("left_foot")).dof_offset, 25);
}

TEST(MjcfLoader, BodyOrientations) {
  const std::string xml = mjcf(
      "<body name=\"q\" quat=\"0 1 0 0\"/>"
      "<body name=\"aa\" axisangle=\"0 0 2 90\"/>"
      "<body name=\"e\" euler=\"90 0 90\"/>"
      "<body name=\"z\" zaxis=\"1 0 0\"/>"
      "<body name=\"xy\" xyaxes=\"0 1 0 -1 0 0\"/>");
  const ModelSpec spec = parse(xml);
  ASSERT_EQ(spec.bodies.size(), 6u);
  // MJCF writes w x y z.
  EXPECT_LT(rotation_error(spec.bodies[1].local_rot, Quat(0, 1, 0, 0)), 1e-12);
  EXPECT_LT(
      rotation_error(spec.bodies[2].local_rot, Quat(Eigen::AngleAxisd(kPi / 2, Vec3::UnitZ()))),
      1e-12);
  // Default eulerseq xyz: intrinsic, R = Rx(a) Ry(b) Rz(c).
  const Quat euler = Quat(Eigen::AngleAxisd(kPi / 2, Vec3::UnitX())) *
                     Quat(Eigen::AngleAxisd(kPi / 2, Vec3::UnitZ()));
  EXPECT_LT(rotation_error(spec.bodies[3].local_rot, euler), 1e-12);
  EXPECT_LT((spec.bodies[4].local_rot * Vec3::UnitZ() - Vec3::UnitX()).norm(), 1e-12);
  EXPECT_LT(
      rotation_error(spec.bodies[5].local_rot, Quat(Eigen::AngleAxisd(kPi / 2, Vec3::UnitZ()))),
      1e-12);
}

TEST(MjcfLoader, CompilerAngleAndEulerSequence) {
  const std::string head = "<compiler angle=\"radian\" eulerseq=\"XYZ\"/>";
  const ModelSpec spec =
      parse(mjcf("<body name=\"e\" euler=\"0.5 0 1\"><joint range=\"-1 2\"/></body>"
                 "<body name=\"aa\" axisangle=\"1 0 0 0.25\"/>",
                 head));
  // Upper case: fixed axes, R = Rz(c) Ry(b) Rx(a).
  const Quat expected =
      Quat(Eigen::AngleAxisd(1.0, Vec3::UnitZ())) * Quat(Eigen::AngleAxisd(0.5, Vec3::UnitX()));
  EXPECT_LT(rotation_error(spec.bodies[1].local_rot, expected), 1e-12);
  EXPECT_EQ(spec.bodies[1].limits.lower[0], -1.0);
  EXPECT_EQ(spec.bodies[1].limits.upper[0], 2.0);
  EXPECT_LT(rotation_error(spec.bodies[2].local_rot, Quat(Eigen::AngleAxisd(0.25, Vec3::UnitX()))),
            1e-12);
}

TEST(MjcfLoader, DefaultClassesCascade) {
  const std::string head =
      "<default><joint axis=\"0 1 0\"/><geom size=\"0.5\"/>"
      "  <default class=\"limb\"><geom type=\"capsule\" size=\"0.1 0.2\"/><joint range=\"-10 10\"/>"
      "    <default class=\"tip\"><geom type=\"box\" size=\"1 2 3\"/></default>"
      "  </default>"
      "</default>";
  const ModelSpec spec = parse(
      mjcf("<geom/>"
           "<body name=\"a\" childclass=\"limb\"><joint/><geom/><geom class=\"tip\"/>"
           "  <body name=\"b\"><joint class=\"main\"/><geom type=\"sphere\" size=\"0.3\"/></body>"
           "</body>",
           head));
  ASSERT_EQ(spec.bodies.size(), 3u);
  // Main class: default geom type sphere, size from the main default.
  EXPECT_EQ(spec.bodies[0].geoms[0].type, GeomType::kSphere);
  EXPECT_EQ(spec.bodies[0].geoms[0].size[0], 0.5);
  const Body& a = spec.bodies[1];
  EXPECT_EQ(a.joint, JointType::kHinge);   // MuJoCo's default joint type
  EXPECT_EQ(a.hinge_axis, Vec3::UnitY());  // inherited from the main class
  EXPECT_NEAR(a.limits.upper[0], 10 * kDeg, 1e-15);
  EXPECT_EQ(a.geoms[0].type, GeomType::kCapsule);
  EXPECT_EQ(a.geoms[0].size, Vec3(0.1, 0.2, 0));
  EXPECT_EQ(a.geoms[1].type, GeomType::kBox);
  EXPECT_EQ(a.geoms[1].size, Vec3(1, 2, 3));
  // Child bodies inherit childclass; class="main" on the element overrides it.
  const Body& b = spec.bodies[2];
  EXPECT_EQ(b.parent, 1);
  EXPECT_TRUE(b.limits.lower.empty());
  EXPECT_EQ(b.geoms[0].type, GeomType::kSphere);
}

TEST(MjcfLoader, BallJointsAndLimits) {
  const ModelSpec spec =
      parse(mjcf("<body name=\"b\"><joint type=\"ball\" range=\"0 45\"/></body>"
                 "<body name=\"off\"><joint limited=\"false\" range=\"0 1\"/></body>"));
  EXPECT_EQ(spec.bodies[1].joint, JointType::kSpherical);
  EXPECT_EQ(spec.bodies[1].num_dofs, 3);
  EXPECT_NEAR(spec.bodies[1].limits.upper[0], kPi / 4, 1e-15);
  EXPECT_TRUE(spec.bodies[2].limits.lower.empty());
  EXPECT_EQ(spec.bodies[2].dof_offset, 3);
}

TEST(MjcfLoader, HingeRangesFollowLimitedAutolimitsAndAngle) {
  // Default autolimits (MuJoCo 3): a range alone limits; limited="false" keeps it free; a
  // class default's limited="true" applies; degrees by default.
  const ModelSpec spec = parse(mjcf(
      "<body name=\"auto\"><joint range=\"-90 45\"/></body>"
      "<body name=\"free\"><joint limited=\"false\" range=\"-1 1\"/></body>"
      "<body name=\"cls\" childclass=\"lim\"><joint range=\"-10 10\"/></body>"
      "<body name=\"none\"><joint/></body>",
      "<default><default class=\"lim\"><joint limited=\"true\"/></default></default>"));
  EXPECT_NEAR(spec.bodies[1].limits.lower[0], -kPi / 2, 1e-15);
  EXPECT_NEAR(spec.bodies[1].limits.upper[0], kPi / 4, 1e-15);
  EXPECT_TRUE(spec.bodies[2].limits.lower.empty());
  EXPECT_NEAR(spec.bodies[3].limits.upper[0], 10 * kDeg, 1e-15);
  EXPECT_TRUE(spec.bodies[4].limits.lower.empty());
  // autolimits="false": limited="true" is needed (MuJoCo 2's rule); radians as given.
  const ModelSpec old = parse(mjcf("<body name=\"a\"><joint limited=\"true\" range=\"-1 2\"/></body>",
                                   "<compiler autolimits=\"false\" angle=\"radian\"/>"));
  EXPECT_EQ(old.bodies[1].limits.lower[0], -1.0);
  EXPECT_EQ(old.bodies[1].limits.upper[0], 2.0);
}

TEST(MjcfLoader, MeshGeomsResolveMeshdir) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("motionopt_mjcf_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir / "meshes");
  std::ofstream(dir / "meshes" / "head.obj") << "v 0 0 0\n";
  const std::string head =
      "<compiler meshdir=\"meshes\"/><asset><mesh name=\"head_mesh\" file=\"head.obj\" "
      "scale=\"2 2 3\"/><mesh file=\"head.obj\"/></asset>";
  const ModelSpec spec = parse(mjcf("<geom type=\"mesh\" mesh=\"head_mesh\" pos=\"0 0 1\"/>"
                                    "<geom type=\"mesh\" mesh=\"head\"/>",
                                    head),
                               dir.string());
  const Geom& g = spec.bodies[0].geoms[0];
  EXPECT_EQ(g.type, GeomType::kMesh);
  EXPECT_TRUE(std::filesystem::equivalent(g.mesh_file, dir / "meshes" / "head.obj"));
  EXPECT_EQ(g.mesh_scale, Vec3(2, 2, 3));
  EXPECT_EQ(g.pos, Vec3(0, 0, 1));
  EXPECT_EQ(spec.bodies[0].geoms[1].mesh_scale, Vec3::Ones());  // named after the file stem
  std::filesystem::remove_all(dir);
}

TEST(MjcfLoader, ContactBodiesFromCustomText) {
  const std::string xml =
      "<mujoco><custom><text name=\"contact_bodies\" data=\"root  b\"/></custom>"
      "<worldbody><geom type=\"plane\" size=\"1 1 1\"/><body name=\"root\"><body name=\"a\"/>"
      "<body name=\"b\"/></body></worldbody></mujoco>";
  const Model model(parse(xml));
  EXPECT_EQ(model.contact_body_indices(), (std::vector<int>{0, 2}));
  EXPECT_EQ(model.body(0).joint, JointType::kRoot);  // a root without a joint is still the root
}

struct MalformedCase {
  const char* label;
  std::string xml;
  std::vector<std::string> expected;  // substrings of the message
};

class MalformedMjcf : public ::testing::TestWithParam<MalformedCase> {};

TEST_P(MalformedMjcf, ErrorNamesFileAndProblem) {
  const MalformedCase& c = GetParam();
  try {
    parse_mjcf_string(c.xml, "bad_model.xml", "/nonexistent_dir_for_tests");
    FAIL() << "no error for " << c.label;
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("bad_model.xml: ", 0), 0u) << message;
    for (const std::string& part : c.expected)
      EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' not in: " << message;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Table, MalformedMjcf,
    ::testing::Values(
        MalformedCase{"missing_body_name",
                      mjcf("<body pos=\"0 0 1\"/>"),
                      {"child of 'root'", "'name'", "missing"}},
        MalformedCase{"unknown_joint_type",
                      mjcf("<body name=\"b\"><joint name=\"j\" type=\"screw\"/></body>"),
                      {"body 'b'", "joint 'j'", "'type'", "screw"}},
        MalformedCase{"bad_number",
                      mjcf("<body name=\"b\" pos=\"0 x1 0\"/>"),
                      {"body 'b'", "'pos'", "0 x1 0"}},
        MalformedCase{
            "two_hinges",
            mjcf("<body name=\"b\"><joint axis=\"1 0 0\"/><joint axis=\"0 1 0\"/></body>"),
            {"body 'b'", "'joint'", "2 hinge joints"}},
        MalformedCase{"joint_pos_offset",
                      mjcf("<body name=\"b\"><joint name=\"j\" pos=\"0 0 0.1\"/></body>"),
                      {"body 'b'", "joint 'j'", "'pos'", "offsets"}},
        MalformedCase{"slide_joint",
                      mjcf("<body name=\"b\"><joint name=\"s\" type=\"slide\"/></body>"),
                      {"body 'b'", "joint 's'", "slide"}},
        MalformedCase{"missing_mesh_file",
                      mjcf("<geom type=\"mesh\" mesh=\"m\"/>",
                           "<asset><mesh name=\"m\" file=\"nope.obj\"/></asset>"),
                      {"mesh asset 'm'", "'file'", "not found", "nope.obj"}},
        MalformedCase{"bad_quat_length",
                      mjcf("<body name=\"b\" quat=\"1 0 0\"/>"),
                      {"body 'b'", "'quat'", "expected 4 numbers, got 3"}},
        MalformedCase{
            "two_top_bodies",
            "<mujoco><worldbody><body name=\"a\"/><body name=\"c\"/></worldbody></mujoco>",
            {"<worldbody>", "exactly one top body", "'c'"}},
        MalformedCase{
            "no_top_body", "<mujoco><worldbody/></mujoco>", {"<worldbody>", "found none"}},
        MalformedCase{"free_joint_below_root",
                      mjcf("<body name=\"b\"><freejoint/></body>"),
                      {"body 'b'", "free joints are only allowed in the root"}},
        MalformedCase{"unknown_class",
                      mjcf("<body name=\"b\" childclass=\"nope\"/>"),
                      {"body 'b'", "'class'", "unknown default class 'nope'"}},
        MalformedCase{"fromto_box",
                      mjcf("<geom name=\"g\" type=\"box\" fromto=\"0 0 0 0 0 1\" size=\"1 1 1\"/>"),
                      {"geom 'g'", "'fromto'", "box"}},
        MalformedCase{"plane_in_body",
                      mjcf("<geom name=\"p\" type=\"plane\" size=\"1 1 1\"/>"),
                      {"geom 'p'", "plane"}},
        MalformedCase{
            "sphere_without_size", mjcf("<geom name=\"g\"/>"), {"geom 'g'", "'size'", "missing"}},
        MalformedCase{"unsupported_geom_type",
                      mjcf("<geom name=\"e\" type=\"ellipsoid\" size=\"1 1 1\"/>"),
                      {"geom 'e'", "ellipsoid"}},
        MalformedCase{"bad_compiler_angle",
                      mjcf("", "<compiler angle=\"grad\"/>"),
                      {"<compiler>", "'angle'", "grad"}},
        MalformedCase{"zero_axis",
                      mjcf("<body name=\"b\"><joint name=\"j\" axis=\"0 0 0\"/></body>"),
                      {"joint 'j'", "'axis'", "non-zero"}},
        MalformedCase{"hinge_in_root",
                      "<mujoco><worldbody><body name=\"r\"><joint/></body></worldbody></mujoco>",
                      {"body 'r'", "root body must have one free joint"}},
        MalformedCase{"two_orientations",
                      mjcf("<body name=\"b\" quat=\"1 0 0 0\" euler=\"0 0 1\"/>"),
                      {"body 'b'", "more than one orientation"}},
        MalformedCase{"xml_syntax", "<mujoco><worldbody>", {"XML parse error"}},
        MalformedCase{
            "unsupported_element", mjcf("<frame pos=\"0 0 1\"/>"), {"body 'root'", "<frame>"}},
        MalformedCase{"unknown_mesh",
                      mjcf("<geom name=\"g\" type=\"mesh\" mesh=\"ghost\"/>"),
                      {"geom 'g'", "'mesh'", "ghost"}},
        MalformedCase{"range_without_limited_and_no_autolimits",
                      mjcf("<body name=\"b\"><joint name=\"j\" range=\"-1 1\"/></body>",
                           "<compiler autolimits=\"false\"/>"),
                      {"joint 'j'", "'limited'", "autolimits"}},
        MalformedCase{"bad_autolimits",
                      mjcf("", "<compiler autolimits=\"yes\"/>"),
                      {"<compiler>", "'autolimits'", "yes"}},
        // Finite numbers whose sums overflow (found by the MJCF fuzzer): refused by size.
        MalformedCase{"huge_fromto",
                      mjcf("<geom name=\"g\" type=\"capsule\" size=\"0.05\" "
                           "fromto=\"0 1e308 0 0 0 -0.4\"/>"),
                      {"geom 'g'", "'fromto'", "within 1e9 m"}},
        MalformedCase{"huge_body_pos",
                      mjcf("<body name=\"b\" pos=\"1e308 0 0\"><body name=\"c\" "
                           "pos=\"1e308 0 0\"/></body>"),
                      {"body 'b'", "'pos'", "within 1e9 m"}},
        MalformedCase{"huge_geom_size",
                      mjcf("<geom name=\"g\" type=\"box\" size=\"1 1e300 1\"/>"),
                      {"geom 'g'", "'size'", "within 1e9 m"}},
        MalformedCase{"inverted_range",
                      mjcf("<body name=\"b\"><joint name=\"j\" range=\"10 -10\"/></body>"),
                      {"joint 'j'", "'range'", "lower <= upper"}}),
    [](const ::testing::TestParamInfo<MalformedCase>& info) {
      return std::string(info.param.label);
    });

std::string nested(const std::string& open, const std::string& close, int depth) {
  std::string xml;
  for (int k = 0; k < depth; ++k) xml += open;
  for (int k = 0; k < depth; ++k) xml += close;
  return xml;
}

// Deep enough to overflow the stack of a recursive parser without the nesting bound.
TEST(MjcfLoader, RefusesAbsurdNestingInsteadOfOverflowingTheStack) {
  const std::string bodies = "<mujoco><worldbody>" +
                             nested("<body name=\"b\">", "</body>", 200000) +
                             "</worldbody></mujoco>";
  const std::string defaults = "<mujoco>" + nested("<default class=\"c\">", "</default>", 200000) +
                               "<worldbody><body name=\"r\"/></worldbody></mujoco>";
  for (const std::string* xml : {&bodies, &defaults}) {
    try {
      parse_mjcf_string(*xml, "deep.xml", "");
      FAIL() << "no error";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("deep.xml: "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("nested deeper than 1000 levels"), std::string::npos)
          << e.what();
    }
  }
  // A long but sane chain still loads.
  const ModelSpec chain = parse_mjcf_string(
      "<mujoco><worldbody>" + nested("<body name=\"b\">", "</body>", 500) + "</worldbody></mujoco>",
      "chain.xml", "");
  EXPECT_EQ(chain.bodies.size(), 500u);
}

TEST(MjcfLoader, LoadMjcfReportsModelErrorsWithTheFileName) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     ("motionopt_dup_" + std::to_string(::getpid()) + ".xml");
  std::ofstream(path) << mjcf("<body name=\"x\"/><body name=\"x\"/>");
  try {
    load_mjcf(path.string());
    FAIL() << "duplicate names accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("duplicate body name"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
  EXPECT_THROW(load_mjcf("/nonexistent/humanoid.xml"), std::runtime_error);
}

}  // namespace
}  // namespace motionopt
