// `motionopt export` and `motionopt view` end to end through CLI11, on PARC's teaser files.
#include "experiments/cli/viewer_commands.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include "experiments/app/example_generator.h"
#include "experiments/app/usage_error.h"

namespace motionopt {
namespace {

std::string shared(const std::string& relative) {
  return std::string(MOTIONOPT_SHARED_DIR) + "/parc/" + relative;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

class ViewerCommandsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::string(MOTIONOPT_BINARY_DIR) + "/viewer_commands_test";
    std::filesystem::create_directories(dir_);
    add_export_command(app_);
    add_view_command(app_);
  }
  void TearDown() override { ::unsetenv("MOTIONOPT_VIEWER_BUNDLE"); }
  void run(const std::string& command_line) { app_.parse(command_line, false); }
  std::string common() const {
    return " --char " + shared("humanoid.xml") + " --motion " + shared("cases/teaser/input.pkl");
  }

  CLI::App app_{"test"};
  std::string dir_;
};

TEST_F(ViewerCommandsTest, ExportsGltfWithCompareAndTheFilesOwnTerrain) {
  const std::string out = dir_ + "/teaser.glb";
  run("export" + common() + " --compare " + shared("cases/teaser/parc_opt.pkl") + " --out " + out);
  tinygltf::TinyGLTF loader;
  tinygltf::Model gltf;
  std::string error, warning;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&gltf, &error, &warning, out)) << error;
  ASSERT_EQ(gltf.animations.size(), 1u);
  int found = 0;
  for (const auto& node : gltf.nodes) {
    found += node.name == "terrain" || node.name == "input/pelvis" || node.name == "parc_opt/pelvis";
  }
  EXPECT_EQ(found, 3);
}

TEST_F(ViewerCommandsTest, ExportsBvhByExtension) {
  const std::string out = dir_ + "/teaser.bvh";
  run("export" + common() + " --out " + out + " --bvh-scale 100");
  const std::string text = read_text(out);
  EXPECT_EQ(text.rfind("HIERARCHY\nROOT pelvis", 0), 0u) << text.substr(0, 40);
  EXPECT_NE(text.find("Frames: 58\n"), std::string::npos);
}

TEST_F(ViewerCommandsTest, ExportRejectsUnknownExtensionAndBvhCompare) {
  EXPECT_THROW(run("export" + common() + " --out " + dir_ + "/teaser.txt"), UsageError);
  EXPECT_THROW(run("export" + common() + " --compare " + shared("cases/teaser/parc_opt.pkl") +
                   " --out " + dir_ + "/teaser2.bvh"),
               UsageError);
}

TEST_F(ViewerCommandsTest, ViewWritesThePageWithPenetrationAndLoss) {
  const std::string bundle = dir_ + "/fake.bundle.js";
  std::ofstream(bundle) << "window.fake = 1;";
  ::setenv("MOTIONOPT_VIEWER_BUNDLE", bundle.c_str(), 1);
  const std::string log = dir_ + "/run.log";
  std::ofstream(log) << "{\"iteration\": 0, \"TOTAL\": 3.0, \"terms\": {\"penetration\": 2.0}}\n"
                     << "{\"iteration\": 1, \"TOTAL\": 2.0, \"terms\": {\"penetration\": 1.0}}\n";
  const std::string out = dir_ + "/report.html";
  run("view" + common() + " --compare " + shared("cases/teaser/parc_opt.pkl") + " --log " + log +
      " --out " + out);
  const std::string html = read_text(out);
  const std::string open = "id=\"motionopt-data\">";
  const size_t begin = html.find(open) + open.size();
  const nlohmann::json data =
      nlohmann::json::parse(html.substr(begin, html.find("</script>", begin) - begin));
  ASSERT_EQ(data["motions"].size(), 2u);
  EXPECT_EQ(data["motions"][0]["label"], "input");
  EXPECT_EQ(data["motions"][1]["label"], "parc_opt");
  EXPECT_FALSE(data["motions"][0]["penetration"].is_null());
  EXPECT_FALSE(data["terrain"].is_null());
  EXPECT_EQ(data["loss"]["terms"][0], "TOTAL");
  EXPECT_EQ(data["loss"]["iterations"].size(), 2u);
  // The input penetrates somewhere (the case lowers its root); PARC's result less so.
  double input_max = 0, opt_max = 0;
  for (double d : data["motions"][0]["penetration"]) input_max = std::max(input_max, d);
  for (double d : data["motions"][1]["penetration"]) opt_max = std::max(opt_max, d);
  EXPECT_GT(input_max, 0.0);
  EXPECT_LT(opt_max, input_max);
}

TEST_F(ViewerCommandsTest, ViewSaysHowToBuildAMissingBundle) {
  ::setenv("MOTIONOPT_VIEWER_BUNDLE", (dir_ + "/missing.js").c_str(), 1);
  try {
    run("view" + common() + " --out " + dir_ + "/nothing.html");
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("build.sh"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/nothing.html"));
}

// The bundled example: a character with a mesh geom (the head), the walk on its stairs
// heightfield beside the clean walk, and the overhang mesh terrain.
TEST_F(ViewerCommandsTest, ExportsAndViewsTheBundledExample) {
  const ExampleOutputs example = generate_example(dir_ + "/example", 1);
  const std::string args = " --char " + example.character + " --motion " + example.motion +
                           " --compare " + example.clean_motion;
  const std::string glb = dir_ + "/example.glb";
  run("export" + args + " --terrain " + example.mesh_terrain + " --out " + glb);
  tinygltf::TinyGLTF loader;
  tinygltf::Model gltf;
  std::string error, warning;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&gltf, &error, &warning, glb)) << error;
  bool head_has_mesh = false, has_terrain = false;
  for (const auto& node : gltf.nodes) {
    if (node.name == "walk_stairs/head") head_has_mesh = node.mesh >= 0;
    has_terrain = has_terrain || node.name == "terrain";
  }
  EXPECT_TRUE(head_has_mesh);
  EXPECT_TRUE(has_terrain);

  const std::string bundle = dir_ + "/fake.bundle.js";
  std::ofstream(bundle) << "window.fake = 1;";
  ::setenv("MOTIONOPT_VIEWER_BUNDLE", bundle.c_str(), 1);
  const std::string html = dir_ + "/example.html";
  run("view" + args + " --out " + html);
  EXPECT_NE(read_text(html).find("\"label\":\"walk_stairs_clean\""), std::string::npos);
}

}  // namespace
}  // namespace motionopt
