// The MJCF scene reader on the generated level (every solid as the generator meant it) and
// on bad input (one error naming the file, the element and the attribute).
#include "geometry/scene/mjcf_scene.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "geometry/scene/generated_level.h"
#include "geometry/scene/png_gray.h"
#include "tests/common/temp_dir.h"

namespace motionopt {
namespace {

std::string temp_dir(const std::string& name) {
  return testing::fresh_temp_dir("scene_" + name);
}

void write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

void expect_same_solids(const std::vector<Solid>& got, const std::vector<Solid>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < got.size(); ++i) {
    SCOPED_TRACE(want[i].name + " read as " + got[i].name);
    EXPECT_EQ(got[i].type, want[i].type);
    EXPECT_LT((got[i].size - want[i].size).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((got[i].pos - want[i].pos).norm(), 1e-12);
    EXPECT_LT((got[i].rot.toRotationMatrix() - want[i].rot.toRotationMatrix()).norm(), 1e-12);
    EXPECT_NE(got[i].name.find(want[i].name), std::string::npos);
    if (want[i].heightfield) {
      ASSERT_TRUE(got[i].heightfield);
      EXPECT_EQ(got[i].heightfield->nrow, want[i].heightfield->nrow);
      EXPECT_EQ(got[i].heightfield->ncol, want[i].heightfield->ncol);
      EXPECT_EQ(got[i].heightfield->elevation, want[i].heightfield->elevation);
    }
    if (want[i].mesh) {
      ASSERT_TRUE(got[i].mesh);
      ASSERT_EQ(got[i].mesh->vertices.size(), want[i].mesh->vertices.size());
      for (size_t k = 0; k < want[i].mesh->vertices.size(); ++k)
        EXPECT_LT((got[i].mesh->vertices[k] - want[i].mesh->vertices[k]).norm(), 1e-12);
      EXPECT_EQ(got[i].mesh->triangles, want[i].mesh->triangles);
    }
  }
}

TEST(MjcfScene, GeneratedLevelReadsAsItsSolids) {
  const std::string dir = temp_dir("level");
  const GeneratedLevel level = write_generated_level(dir);
  EXPECT_GE(level.solids.size(), 110u);
  const Scene scene = read_mjcf_scene(level.xml_path);
  expect_same_solids(scene.solids, level.solids);
  // What was skipped, in one line.
  for (const char* part : {"2 geoms of 1 jointed bodies", "1 visual-only geoms", "<actuator> x1",
                           "<sensor> x1", "stray </mujoco> x1", "<light> x1", "<texture> x1"})
    EXPECT_NE(scene.ignored.find(part), std::string::npos) << part << " in: " << scene.ignored;
  // Every file read, for content hashes: the MJCF, its include, the PNG and the mesh.
  EXPECT_EQ(scene.files.size(), 4u);
  std::filesystem::remove_all(dir);
}

// A box or ellipsoid along fromto is the first size across in x and y, as MuJoCo reads it
// (2.2.2 measured in mujoco_scene_reference_test): the second size is not used.
TEST(MjcfScene, FromtoBoxAndEllipsoidAreSquareAcross) {
  const Scene scene = parse_mjcf_scene(
      "<mujoco><worldbody><geom name='b' type='box' size='0.1 0.2' fromto='0 0 0 0 0 1'/>"
      "<geom name='e' type='ellipsoid' size='0.3' fromto='0 0 0 2 0 0'/></worldbody></mujoco>",
      "fromto.xml", ".");
  ASSERT_EQ(scene.solids.size(), 2u);
  EXPECT_EQ(scene.solids[0].size, Eigen::Vector4d(0.1, 0.1, 0.5, 0.0));
  EXPECT_EQ(scene.solids[1].size, Eigen::Vector4d(0.3, 0.3, 1.0, 0.0));
}

// Orientations of finite but huge numbers are normalised without overflowing to inf (the
// scene fuzzer's quat="1 1e308 0 0"): a half turn about x, about y, about z.
TEST(MjcfScene, HugeOrientationNumbersStillGiveUnitRotations) {
  const Scene scene = parse_mjcf_scene(
      "<mujoco><worldbody><geom size='1' quat='1 1e308 0 0'/>"
      "<geom size='1' axisangle='0 1e308 1e308 90'/><geom size='1' zaxis='0 1e308 1e308'/>"
      "<geom size='1' xyaxes='1e308 0 0 1e308 1e308 0'/></worldbody></mujoco>",
      "huge.xml", ".");
  ASSERT_EQ(scene.solids.size(), 4u);
  for (const Solid& s : scene.solids) {
    EXPECT_NEAR(s.rot.norm(), 1.0, 1e-12) << s.name;
    EXPECT_TRUE(s.rot.coeffs().allFinite()) << s.name;
  }
  EXPECT_NEAR(std::abs(scene.solids[0].rot.x()), 1.0, 1e-12);
  EXPECT_LT((scene.solids[3].rot.toRotationMatrix() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(MjcfScene, VisualGeomsOnRequest) {
  const std::string dir = temp_dir("visual");
  LevelOptions o;
  o.hfield_and_mesh = false;
  const GeneratedLevel level = write_generated_level(dir, o);
  SceneOptions with_visual;
  with_visual.include_visual_geoms = true;
  const Scene scene = read_mjcf_scene(level.xml_path, with_visual);
  ASSERT_EQ(scene.solids.size(), level.solids.size() + 1);
  EXPECT_NE(scene.solids.back().name.find("ghost"), std::string::npos);
  EXPECT_EQ(scene.solids.back().type, SolidType::kSphere);
  std::filesystem::remove_all(dir);
}

// The scene's one error, checked to name the file, the element and the attribute.
void expect_error(const std::string& path, const std::vector<std::string>& parts) {
  try {
    read_mjcf_scene(path);
    FAIL() << "expected an error for " << path;
  } catch (const std::runtime_error& e) {
    for (const std::string& part : parts)
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos)
          << "'" << part << "' missing in: " << e.what();
  }
}

std::string scene_with(const std::string& assets, const std::string& geoms) {
  return "<mujoco><asset>" + assets + "</asset><worldbody>" + geoms + "</worldbody></mujoco>";
}

TEST(MjcfScene, BadInputIsOneErrorNamingFileElementAndAttribute) {
  const std::string dir = temp_dir("bad");
  auto scene = [&](const std::string& name, const std::string& text) {
    const std::string path = dir + "/" + name;
    write(path, text);
    return path;
  };
  expect_error(scene("type.xml", scene_with("", "<geom name='g' type='sdf' size='1'/>")),
               {"type.xml", "geom 'g'", "attribute 'type'", "'sdf'"});
  expect_error(scene("nomesh.xml", scene_with("<mesh name='m' file='gone.stl'/>",
                                              "<geom name='g' type='mesh' mesh='m'/>")),
               {"nomesh.xml", "mesh asset 'm'", "attribute 'file'", "gone.stl"});
  expect_error(scene("nopng.xml", scene_with("<hfield name='h' file='gone.png' size='1 1 1 1'/>",
                                             "<geom name='g' type='hfield' hfield='h'/>")),
               {"nopng.xml", "hfield asset 'h'", "attribute 'file'", "gone.png"});
  write(dir + "/corrupt.png", "\x89PNG\r\n\x1a\n this is not an image");
  expect_error(
      scene("corrupt.xml", scene_with("<hfield name='h' file='corrupt.png' size='1 1 1 1'/>",
                                      "<geom name='g' type='hfield' hfield='h'/>")),
      {"corrupt.xml", "hfield asset 'h'", "attribute 'file'", "corrupt.png"});
  expect_error(
      scene("count.xml", scene_with("<hfield name='h' nrow='3' ncol='3' elevation='1 2 3 4' "
                                    "size='1 1 1 1'/>",
                                    "<geom name='g' type='hfield' hfield='h'/>")),
      {"count.xml", "hfield asset 'h'", "attribute 'elevation'", "9 numbers, got 4"});
  GrayImage image;
  image.width = 4;
  image.height = 3;
  image.pixels.assign(12, 7);
  write_gray_png(image, dir + "/small.png");
  expect_error(scene("dims.xml", scene_with("<hfield name='h' file='small.png' nrow='4' ncol='4' "
                                            "size='1 1 1 1'/>",
                                            "<geom name='g' type='hfield' hfield='h'/>")),
               {"dims.xml", "hfield asset 'h'", "attribute 'nrow'", "3 rows x 4 columns"});
  expect_error(scene("size.xml", scene_with("", "<geom name='g' type='box' size='1 1'/>")),
               {"size.xml", "geom 'g'", "attribute 'size'"});
  expect_error(scene("fit.xml", scene_with("<mesh name='m' file='x.stl'/>",
                                           "<geom name='g' type='box' mesh='m' size='1 1 1'/>")),
               {"fit.xml", "geom 'g'", "attribute 'mesh'", "fitting"});
  expect_error(scene("class.xml", scene_with("", "<geom name='g' class='nope' size='1'/>")),
               {"class.xml", "geom 'g'", "attribute 'class'", "'nope'"});
  // Each number is finite, but the composed pose (or a fromto length) would overflow.
  expect_error(scene("far.xml", scene_with("", "<body pos='1e308 0 0'><geom name='g' size='1' "
                                               "pos='1e308 0 0'/></body>")),
               {"far.xml", "geom 'g'", "attribute 'pos'", "1e9 m"});
  expect_error(scene("long.xml", scene_with("", "<geom name='g' type='capsule' size='1' "
                                                "fromto='-1e308 0 0 1e308 0 0'/>")),
               {"long.xml", "geom 'g'", "attribute 'fromto'", "1e9 m"});
  // Errors inside an included file name that file.
  write(dir + "/part.xml", "<mujoco><geom name='inner' type='sphere' size='-1'/></mujoco>");
  expect_error(
      scene("include.xml", "<mujoco><worldbody><include file='part.xml'/></worldbody></mujoco>"),
      {"part.xml", "geom 'inner'", "attribute 'size'"});
  write(dir + "/loop.xml", "<mujoco><include file='loop.xml'/></mujoco>");
  expect_error(scene("cycle.xml", "<mujoco><include file='loop.xml'/></mujoco>"),
               {"loop.xml", "<include>", "attribute 'file'", "includes itself"});
  expect_error(scene("gone.xml", "<mujoco><include file='missing.xml'/></mujoco>"),
               {"gone.xml", "<include>", "attribute 'file'", "missing.xml"});
  expect_error(scene("parse.xml", "<mujoco><worldbody><geom></worldbody></mujoco>"),
               {"parse.xml", "XML parse error"});
  std::filesystem::remove_all(dir);
}

TEST(MjcfScene, ElevationAttributeIsNormalisedAsMujocoDoes) {
  const Scene scene = parse_mjcf_scene(
      scene_with("<hfield name='h' nrow='2' ncol='3' elevation='1 3 5 2 4 9' size='2 1 0.5 0.1'/>",
                 "<geom type='hfield' hfield='h' pos='1 2 3'/>"),
      "inline.xml", ".");
  ASSERT_EQ(scene.solids.size(), 1u);
  const SolidHeightfield& hf = *scene.solids[0].heightfield;
  EXPECT_EQ(hf.nrow, 2);
  EXPECT_EQ(hf.ncol, 3);
  const std::vector<double> want = {0.0, 0.25, 0.5, 0.125, 0.375, 1.0};
  EXPECT_EQ(hf.elevation, want);
  EXPECT_EQ(scene.solids[0].size, Eigen::Vector4d(2, 1, 0.5, 0.1));
}

}  // namespace
}  // namespace motionopt
