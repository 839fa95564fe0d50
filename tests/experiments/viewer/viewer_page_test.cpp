// The report page's data JSON and HTML, checked by parsing them back.
#include "io/export/viewer_page.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "geometry/character_points.h"
#include "kinematics/forward_kinematics.h"
#include "teaser_data.h"

namespace motionopt {
namespace {

// Solid below the plane z = height.
class PlaneSdf : public SignedDistance {
 public:
  explicit PlaneSdf(double height) : height_(height) {}
  void query(const Eigen::Vector3d* points, std::size_t count, double* values,
             Eigen::Vector3d* gradients) const override {
    for (std::size_t i = 0; i < count; ++i) {
      values[i] = points[i].z() - height_;
      if (gradients) gradients[i] = Eigen::Vector3d::UnitZ();
    }
  }
  std::string name() const override { return "plane"; }
  std::size_t memory_bytes() const override { return 0; }

 private:
  double height_;
};

// The JSON inside <script id="motionopt-data"> of a page.
nlohmann::json page_data(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"motionopt-data\">";
  const size_t begin = html.find(open);
  EXPECT_NE(begin, std::string::npos);
  const size_t end = html.find("</script>", begin);
  return nlohmann::json::parse(html.substr(begin + open.size(), end - begin - open.size()));
}

class ViewerPageTest : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = std::make_unique<Model>(testing::humanoid());
    input_ = testing::teaser_motion("input");
    optimized_ = testing::teaser_motion("parc_opt");
    terrain_.mesh = testing::teaser_terrain_mesh();
  }
  ViewerInputs inputs() const {
    ViewerInputs in;
    in.model = model_.get();
    in.motions = {{"input", &input_, ""}, {"optimized </script> result", &optimized_, "#00ff00"}};
    in.terrain = &terrain_;
    return in;
  }
  std::unique_ptr<Model> model_;
  MotionFrames input_, optimized_;
  Terrain terrain_;
};

TEST_F(ViewerPageTest, DataHoldsBodiesFramesPosesAndTerrain) {
  const nlohmann::json data = nlohmann::json::parse(viewer_data_json(inputs()));
  const int bodies = model_->num_bodies();
  ASSERT_EQ(data["body_names"].size(), static_cast<size_t>(bodies));
  EXPECT_EQ(data["body_names"][0], model_->body(0).name);
  ASSERT_EQ(data["motions"].size(), 2u);
  const auto& opt = data["motions"][1];
  EXPECT_EQ(opt["frames"], optimized_.num_frames());
  EXPECT_EQ(opt["color"], "#00ff00");
  EXPECT_FALSE(data["motions"][0]["color"].get<std::string>().empty());
  BodyStates states;
  forward_kinematics(*model_, optimized_, states);
  const auto pos = opt["pos"].get<std::vector<double>>();
  ASSERT_EQ(pos.size(), static_cast<size_t>(optimized_.num_frames() * bodies * 3));
  for (int t = 0; t < optimized_.num_frames(); ++t) {
    for (int b = 0; b < bodies; ++b) {
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(pos[(t * bodies + b) * 3 + c], states.position(t, b)[c], 1e-5);
      }
    }
  }
  EXPECT_EQ(opt["contacts"].size(), static_cast<size_t>(optimized_.num_frames() * bodies));
  EXPECT_TRUE(opt["penetration"].is_null());  // no SDF given
  EXPECT_EQ(data["terrain"]["indices"].size(), 3 * terrain_.mesh.triangles.size());
  EXPECT_TRUE(data["loss"].is_null());
  for (const auto& mesh : data["body_meshes"]) EXPECT_FALSE(mesh["indices"].empty());
}

TEST_F(ViewerPageTest, PenetrationIsTheDeepestSamplePointBelowThePlane) {
  const double height = 0.5;  // high enough that the feet are well inside
  PlaneSdf plane(height);
  ViewerInputs in = inputs();
  in.sdf = &plane;
  const nlohmann::json data = nlohmann::json::parse(viewer_data_json(in));
  const auto depth = data["motions"][0]["penetration"].get<std::vector<double>>();
  BodyStates states;
  forward_kinematics(*model_, input_, states);
  const int bodies = model_->num_bodies();
  ASSERT_EQ(depth.size(), static_cast<size_t>(input_.num_frames() * bodies));
  const auto points = sample_body_points(*model_, in.sampling);
  double deepest = 0.0;
  for (int t = 0; t < input_.num_frames(); ++t) {
    for (int b = 0; b < bodies; ++b) {
      double expected = 0.0;
      for (const Vec3& p : points[b]) {
        const Vec3 world = states.position(t, b) + states.rotation(t, b) * p;
        expected = std::max(expected, height - world.z());
      }
      EXPECT_NEAR(depth[t * bodies + b], expected, 1e-5);
      deepest = std::max(deepest, expected);
    }
  }
  EXPECT_GT(deepest, 0.1);  // the test is not vacuous
}

TEST_F(ViewerPageTest, HtmlInlinesDataAndBundleWithoutClosingScriptsEarly) {
  const std::string bundle = "window.bundleRan = '</script>';";
  const std::string html = viewer_page_html("a <b> title", viewer_data_json(inputs()), bundle);
  EXPECT_NE(html.find("<title>a &lt;b&gt; title</title>"), std::string::npos);
  EXPECT_NE(html.find("window.bundleRan = '<\\/script>';"), std::string::npos);
  EXPECT_EQ(html.find("'</script>'"), std::string::npos);
  const nlohmann::json data = page_data(html);
  EXPECT_EQ(data["motions"][1]["label"], "optimized </script> result");
}

TEST_F(ViewerPageTest, WritesThePageWithTheBundleOrSaysHowToBuildIt) {
  const std::string dir = std::string(MOTIONOPT_BINARY_DIR) + "/viewer_page_test";
  std::filesystem::create_directories(dir);
  const std::string bundle = dir + "/fake.bundle.js";
  std::ofstream(bundle) << "window.fakeBundle = 1;";
  ::setenv("MOTIONOPT_VIEWER_BUNDLE", bundle.c_str(), 1);
  const std::string written = write_viewer_page(dir + "/report.html", inputs());
  EXPECT_TRUE(std::filesystem::path(written).is_absolute());
  std::ifstream in(written);
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(html.find("window.fakeBundle = 1;"), std::string::npos);
  EXPECT_EQ(page_data(html)["motions"][0]["frames"], input_.num_frames());

  ::setenv("MOTIONOPT_VIEWER_BUNDLE", (dir + "/missing.js").c_str(), 1);
  try {
    write_viewer_page(dir + "/report2.html", inputs());
    FAIL() << "no error without a bundle";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("build.sh"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/report2.html"));
  ::unsetenv("MOTIONOPT_VIEWER_BUNDLE");
}

}  // namespace
}  // namespace motionopt
