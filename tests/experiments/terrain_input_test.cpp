// --terrain inputs: a cached .vdb grid stands for the terrain on its own.
#include "experiments/app/terrain_input.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "cli_runner.h"
#include "experiments/app/usage_error.h"

namespace motionopt {
namespace {
using namespace motionopt::testing;
namespace fs = std::filesystem;

// A closed box, 1 x 0.8 x 0.5 m, top face at z = 0.2, triangles facing outward.
void write_box_obj(const fs::path& path) {
  std::ofstream out(path);
  for (int i = 0; i < 8; ++i)
    out << "v " << (i & 1 ? 1.0 : 0.0) << " " << (i & 2 ? 0.8 : 0.0) << " " << (i & 4 ? 0.2 : -0.3)
        << "\n";
  out << "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
}

// An open sheet: a 6 x 5 vertex grid over [0, 2.5] x [0, 2] at z = 0.1 x, facing up.
void write_sheet_obj(const fs::path& path) {
  std::ofstream out(path);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 5; ++j) out << "v " << 0.5 * i << " " << 0.5 * j << " " << 0.05 * i << "\n";
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 4; ++j) {
      const int a = i * 5 + j + 1, b = (i + 1) * 5 + j + 1;
      out << "f " << a << " " << b << " " << b + 1 << " " << a + 1 << "\n";
    }
}

// terrain.close_open_mesh: every mesh backend signs the closed sheet alike; without it the
// winding-number backends sign the open sheet the same (solid below), and vdb's error says
// how to close it.
TEST(TerrainInputTest, AnOpenSheetIsClosedOnRequest) {
  const fs::path dir = test_dir();
  write_sheet_obj(dir / "sheet.obj");
  const Terrain sheet = load_terrain_file((dir / "sheet.obj").string());
  TerrainConfig config;
  config.backend = "vdb";
  try {
    make_terrain_sdf(sheet, config);
    FAIL() << "vdb accepted an open sheet";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("terrain.close_open_mesh: true"), std::string::npos)
        << e.what();
  }
  config.close_open_mesh = true;
  const std::vector<Eigen::Vector3d> points = {{1.2, 1.1, 0.5}, {1.2, 1.1, -0.3}, {0.4, 0.3, 0.021}};
  // Distance to the plane z = 0.1 x (walls and floor are farther from these points); the
  // mesh holds float32 vertices, hence 1e-6 for the exact backends.
  std::vector<double> expected;
  for (const Eigen::Vector3d& p : points) expected.push_back((p.z() - 0.1 * p.x()) / std::sqrt(1.01));
  for (const std::string backend : {"embree", "mesh-exact", "vdb", "open embree", "open mesh-exact"}) {
    config.close_open_mesh = backend.rfind("open ", 0) != 0;
    config.backend = config.close_open_mesh ? backend : backend.substr(5);
    const auto sdf = make_terrain_sdf(sheet, config).sdf;
    for (size_t k = 0; k < points.size(); ++k) {
      double value = 0.0;
      Eigen::Vector3d gradient;
      sdf->query(&points[k], 1, &value, &gradient);
      EXPECT_NEAR(value, expected[k], backend == "vdb" ? 0.02 : 1e-6) << backend << " " << k;
    }
  }
}

// backend auto: vdb would refuse the open sheet, so auto signs it with embree (solid below);
// asked to close it, auto keeps vdb; the closed box stays on vdb.
TEST(TerrainInputTest, AutoPicksEmbreeForAnOpenMeshLeftOpen) {
  const fs::path dir = test_dir();
  write_sheet_obj(dir / "sheet.obj");
  write_box_obj(dir / "box.obj");
  const Terrain sheet = load_terrain_file((dir / "sheet.obj").string());
  TerrainConfig config;
  ASSERT_EQ(config.backend, "auto");
  const TerrainSdf open = make_terrain_sdf(sheet, config);
  EXPECT_EQ(open.backend, "embree");
  EXPECT_GT(open.sdf->value(Eigen::Vector3d(1.2, 1.1, 0.5)), 0.0);
  EXPECT_LT(open.sdf->value(Eigen::Vector3d(1.2, 1.1, -0.3)), 0.0);
  config.close_open_mesh = true;
  EXPECT_EQ(make_terrain_sdf(sheet, config).backend, "vdb");
  config.close_open_mesh = false;
  EXPECT_EQ(make_terrain_sdf(load_terrain_file((dir / "box.obj").string()), config).backend, "vdb");
}

// A non-manifold file keeps every face, and one note says what is odd: the box of
// write_box_obj with its top quad listed twice and a fin standing on its top edge.
TEST(TerrainInputTest, ANonManifoldMeshKeepsEveryFaceAndSaysSoOnce) {
  const fs::path dir = test_dir();
  write_box_obj(dir / "sloppy.obj");
  {
    std::ofstream out(dir / "sloppy.obj", std::ios::app);
    out << "f 5 6 8 7\nv 0 0.8 0.2\nv 1 0.8 0.2\nv 0.5 1.0 0.9\nf 9 10 11\n";
  }
  ::testing::internal::CaptureStderr();
  const Terrain terrain = load_terrain_file((dir / "sloppy.obj").string());
  const std::string note = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(terrain.mesh.triangles.size(), 15u);  // 6 quads, the repeated quad, the fin
  EXPECT_NE(note.find("every face is kept (2 repeated, 0 of zero area, 5 edges shared by more "
                      "than two faces, 2 open edges)"),
            std::string::npos)
      << note;
  EXPECT_EQ(std::count(note.begin(), note.end(), '\n'), 1) << note;
  // vdb builds it (the fin bounds no solid), and signs under the top as inside.
  TerrainConfig config;
  config.backend = "vdb";
  const auto sdf = make_terrain_sdf(terrain, config).sdf;
  EXPECT_LT(sdf->value(Eigen::Vector3d(0.5, 0.4, 0.1)), 0.0);
  EXPECT_GT(sdf->value(Eigen::Vector3d(0.5, 0.4, 0.3)), 0.0);
}

// The vdb backend's grid for the box, cached under dir/cache; returns the grid file.
fs::path cache_box_grid(const fs::path& dir, std::unique_ptr<SignedDistance>* backend) {
  write_box_obj(dir / "box.obj");
  TerrainConfig config;
  config.backend = "vdb";
  config.voxel_size = 0.02;
  config.exterior_band = 0.1;
  config.interior_band = 0.08;
  config.cache_dir = (dir / "cache").string();
  *backend = make_terrain_sdf(load_terrain_file((dir / "box.obj").string()), config).sdf;
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir / "cache")) files.push_back(entry.path());
  EXPECT_EQ(files.size(), 1u);
  return files.empty() ? fs::path() : files[0];
}

TEST(TerrainInputTest, AVdbFileIsAGridTerrainWithoutMesh) {
  const fs::path dir = test_dir();
  std::unique_ptr<SignedDistance> backend;
  const fs::path grid = cache_box_grid(dir, &backend);
  const Terrain terrain = load_terrain_file(grid.string());
  EXPECT_EQ(terrain.grid_file, grid.string());
  EXPECT_TRUE(terrain.mesh.triangles.empty());
  EXPECT_FALSE(terrain.heightfield);
  EXPECT_EQ(make_terrain_sdf(terrain, TerrainConfig{}).backend, "vdb");
  EXPECT_THROW(require_terrain_mesh(terrain, "view"), UsageError);
  EXPECT_NO_THROW(require_terrain_mesh(load_terrain_file((dir / "box.obj").string()), "view"));
}

// terrain.far_field / far_voxel_size / far_exterior_band reach the vdb backend.
TEST(TerrainInputTest, TheFarFieldKeysReachTheVdbBackend) {
  const fs::path dir = test_dir();
  write_box_obj(dir / "box.obj");
  const Terrain box = load_terrain_file((dir / "box.obj").string());
  TerrainConfig config;
  config.backend = "vdb";
  config.voxel_size = 0.04;
  config.exterior_band = 0.2;
  config.interior_band = 0.12;
  config.cache_dir = (dir / "far-cache").string();
  config.far_field = "coarse";
  config.far_voxel_size = 0.1;
  config.far_exterior_band = 0.6;
  EXPECT_EQ(make_terrain_sdf(box, config).backend, "vdb");
  // The band grid and the coarse grid, each cached.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir / "far-cache"), fs::directory_iterator()),
            2);
  config.far_voxel_size = 0.02;  // finer than voxel_size: the factory names the option
  try {
    make_terrain_sdf(box, config);
    ADD_FAILURE() << "expected UsageError";
  } catch (const UsageError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("terrain.far_voxel_size: ", 0), 0u) << e.what();
    // In the config's words: the key, not the factory's option, and no function of ours.
    EXPECT_NE(std::string(e.what()).find(">= voxel_size"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("SdfOptions"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("make_signed_distance"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("box.obj"), std::string::npos) << e.what();
  }
}

TEST(TerrainInputTest, AClipsTerrainIsTheGivenFileElseTheMotionsOwn) {
  const fs::path dir = test_dir();
  write_box_obj(dir / "box.obj");
  Heightfield own;
  own.nx = 2;
  own.ny = 3;
  own.dx = 0.5;
  own.heights = {0, 0.1, 0.2, 0.3, 0.4, 0.5};
  const std::optional<Terrain> given = clip_terrain((dir / "box.obj").string(), own, "m.pkl");
  ASSERT_TRUE(given.has_value());
  EXPECT_FALSE(given->heightfield);
  EXPECT_EQ(given->source, (dir / "box.obj").string());
  const Terrain fallback = require_clip_terrain("", own, "m.pkl");
  ASSERT_TRUE(fallback.heightfield.has_value());
  EXPECT_EQ(fallback.heightfield->heights, own.heights);
  EXPECT_EQ(fallback.source, "m.pkl (terrain_data)");
  EXPECT_FALSE(clip_terrain("", std::nullopt, "m.pkl").has_value());
  try {
    require_clip_terrain("", std::nullopt, "m.pkl");
    ADD_FAILURE() << "expected UsageError";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("m.pkl holds no terrain_data"), std::string::npos)
        << e.what();
  }
  Config config;
  EXPECT_EQ(terrain_path_of("", config), "");
  EXPECT_EQ(terrain_path_of("t.obj", config), "t.obj");
  config.terrain.file = (dir / "box.obj").string();
  EXPECT_EQ(terrain_path_of("", config), (dir / "box.obj").string());
  EXPECT_EQ(terrain_path_of("t.obj", config), "t.obj");
}

TEST(TerrainInputTest, SdfCommandOnACachedGridGivesTheBackendsInBandValues) {
  const fs::path dir = test_dir();
  std::unique_ptr<SignedDistance> backend;
  const fs::path grid = cache_box_grid(dir, &backend);
  // Vertical lines through the top face and one point far above.
  std::vector<Eigen::Vector3d> points;
  for (double x : {0.13, 0.52, 0.871})
    for (double z = 0.1; z < 0.3; z += 0.0037) points.emplace_back(x, 0.41, z);
  points.emplace_back(0.5, 0.4, 3.0);
  nlohmann::json list = nlohmann::json::array();
  for (const auto& p : points) list.push_back({p.x(), p.y(), p.z()});
  std::ofstream(dir / "q.json") << list.dump();
  const CliResult r = run_cli({"sdf", "--terrain", grid.string(), "--points",
                               (dir / "q.json").string(), "--out", (dir / "d.json").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json out = read_json(dir / "d.json");
  EXPECT_EQ(out["backend"], "vdb");
  ASSERT_EQ(out["value"].size(), points.size());
  int in_band = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    double v;
    Eigen::Vector3d g;
    backend->query(&points[i], 1, &v, &g);
    if (std::abs(v) > 0.03) continue;  // the grid answers here (bands 0.1 / 0.08, 2 cm voxels)
    ++in_band;
    EXPECT_EQ(out["value"][i].get<double>(), v) << points[i].transpose();
    for (int k = 0; k < 3; ++k) EXPECT_EQ(out["gradient"][i][k].get<double>(), g[k]);
  }
  EXPECT_GT(in_band, 20);
  // Far above: no far field, the band value.
  EXPECT_NEAR(out["value"].back().get<double>(), 0.1, 1e-6);
}

TEST(TerrainInputTest, EvalTakesAGridAndCommandsThatNeedAMeshSaySo) {
  const fs::path dir = test_dir();
  std::unique_ptr<SignedDistance> backend;
  const fs::path grid = cache_box_grid(dir, &backend);
  const std::string character = shared("parc/humanoid.xml");
  const std::string motion = shared("parc/cases/teaser/input.pkl");
  const CliResult eval =
      run_cli({"eval", "--char", character, "--motion", motion, "--terrain", grid.string()});
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  EXPECT_TRUE(std::isfinite(nlohmann::json::parse(eval.out)["TOTAL"].get<double>())) << eval.out;

  const CliResult constraints =
      run_cli({"constraints", "--char", character, "--motion", motion, "--terrain", grid.string(),
               "--out", (dir / "bc.json").string()});
  EXPECT_EQ(constraints.exit_code, 2);
  EXPECT_NE(constraints.err.find("has no mesh"), std::string::npos) << constraints.err;
  EXPECT_NE(constraints.err.find(grid.string()), std::string::npos) << constraints.err;
  const CliResult exported =
      run_cli({"export", "--char", character, "--motion", motion, "--terrain", grid.string(),
               "--out", (dir / "x.glb").string()});
  EXPECT_EQ(exported.exit_code, 2);
  EXPECT_NE(exported.err.find("has no mesh"), std::string::npos) << exported.err;
}

}  // namespace
}  // namespace motionopt
