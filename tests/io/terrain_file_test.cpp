#include "io/terrain_file.h"

#include <gtest/gtest.h>

#include "io/motion_file.h"
#include "io/pickle_writer.h"
#include "tests/io/io_test_util.h"

namespace motionopt {
namespace {

void expect_same_heightfield(const Heightfield& a, const Heightfield& b, const std::string& what) {
  EXPECT_EQ(a.nx, b.nx) << what;
  EXPECT_EQ(a.ny, b.ny) << what;
  EXPECT_EQ(a.heights, b.heights) << what;
  EXPECT_EQ(a.maxmin, b.maxmin) << what;
  EXPECT_EQ(a.min_point, b.min_point) << what;
  EXPECT_EQ(a.dx, b.dx) << what;
}

std::string error_of(const std::string& path) {
  try {
    read_terrain_data(path);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ReadTerrainData, GivesTheHeightfieldReadMotionFileGivesWithoutAModel) {
  const std::string d = test::parc_dir();
  for (const std::string& path : {d + "/cases/teaser/input.pkl", d + "/cases/teaser/input.json",
                                  d + "/motions/TEASER_TERRAIN.pkl"}) {
    const std::optional<Heightfield> terrain = read_terrain_data(path);
    const MotionFile file = read_motion_file(path, test::humanoid());
    ASSERT_TRUE(terrain.has_value()) << path;
    ASSERT_TRUE(file.terrain.has_value()) << path;
    EXPECT_GT(terrain->nx * terrain->ny, 100) << path;
    expect_same_heightfield(*terrain, *file.terrain, path);
  }
  // The pickle and its JSON twin hold the same terrain.
  expect_same_heightfield(*read_terrain_data(d + "/cases/teaser/input.pkl"),
                          *read_terrain_data(d + "/cases/teaser/input.json"), "teaser twins");
}

TEST(ReadTerrainData, TakesTerrainOnlyJsonAndSaysWhenThereIsNone) {
  const test::ScratchDir dir;
  test::write_text(dir.file("t.json"),
                   R"({"terrain_data": {"hf": [[0.0, 0.5], [0.25, 1.0], [0.0, 0.0]],
                       "min_point": [-1.0, 2.0], "dx": 0.5}})");
  const std::optional<Heightfield> terrain = read_terrain_data(dir.file("t.json"));
  ASSERT_TRUE(terrain.has_value());
  EXPECT_EQ(terrain->nx, 3);
  EXPECT_EQ(terrain->ny, 2);
  EXPECT_EQ(terrain->heights, (std::vector<double>{0.0, 0.5, 0.25, 1.0, 0.0, 0.0}));
  EXPECT_EQ(terrain->min_point, Eigen::Vector2d(-1.0, 2.0));
  EXPECT_EQ(terrain->dx, 0.5);

  test::write_text(dir.file("null.json"), R"({"terrain_data": null})");
  EXPECT_FALSE(read_terrain_data(dir.file("null.json")).has_value());
  test::write_text(dir.file("none.json"), R"({"motion_data": {}})");
  EXPECT_FALSE(read_terrain_data(dir.file("none.json")).has_value());

  // MimicKit motions carry no terrain.
  MotionFile motion =
      read_motion_file(test::parc_dir() + "/cases/teaser/input.pkl", test::humanoid());
  write_motion_file(dir.file("mimickit.pkl"), motion, test::humanoid(),
                    MotionFileFormat::kMimicKit);
  EXPECT_FALSE(read_terrain_data(dir.file("mimickit.pkl")).has_value());
}

TEST(ReadTerrainData, NamesTheFileAndFieldOfBadInput) {
  const test::ScratchDir dir;
  test::write_text(dir.file("no_hf.json"), R"({"terrain_data": {"min_point": [0, 0], "dx": 0.1}})");
  std::string what = error_of(dir.file("no_hf.json"));
  EXPECT_NE(what.find(dir.file("no_hf.json")), std::string::npos) << what;
  EXPECT_NE(what.find("terrain_data.hf"), std::string::npos) << what;

  test::write_text(dir.file("list.json"), "[1, 2]");
  what = error_of(dir.file("list.json"));
  EXPECT_NE(what.find("terrain_data"), std::string::npos) << what;

  PickleValue other = PickleValue::dict();
  other.set("something", PickleValue::integer(3));
  test::write_text(dir.file("other.pkl"), write_pickle(other));
  what = error_of(dir.file("other.pkl"));
  EXPECT_NE(what.find(dir.file("other.pkl")), std::string::npos) << what;
  EXPECT_NE(what.find("not a PARC ms file"), std::string::npos) << what;
}

}  // namespace
}  // namespace motionopt
