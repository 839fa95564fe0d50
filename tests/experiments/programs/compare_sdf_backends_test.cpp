// End-to-end: compare_sdf_backends --quick, then checks on what it wrote.
#include <cmath>
#include <map>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "tests/experiments/programs/program_runner.h"
#include "tests/experiments/programs/sloppy_file_names.h"

namespace motionopt::experiments {
namespace {

class CompareSdfBackends : public testing::QuickRun<CompareSdfBackends> {
 public:
  static constexpr const char* kProgram = "compare_sdf_backends";
  static constexpr const char* kExe = COMPARE_SDF_BACKENDS_EXE;
};

TEST_F(CompareSdfBackends, RunsAndWritesEveryFile) {
  ASSERT_EQ(exit_code_, 0) << testing::log_of(*out_);
  testing::expect_files(*out_, {"results.json", "results.md", "backends.csv", "backends.md",
                                "errors_by_band.csv", "errors_by_band.md"});
}

TEST_F(CompareSdfBackends, CoversHeightfieldAndMeshTerrainsWithEveryBackend) {
  const auto rows = testing::table_rows(*results_, "backends");
  std::set<std::string> kinds, backends;
  for (const auto& r : rows) {
    kinds.insert(r.at("kind").get<std::string>());
    backends.insert(r.at("backend").get<std::string>());
  }
  EXPECT_EQ(kinds, (std::set<std::string>{"heightfield", "mesh", "scene", "sloppy-mesh"}));
  EXPECT_EQ(backends, (std::set<std::string>{"heightfield", "primitives", "vdb", "vdb-coarse",
                                             "mesh-exact", "embree"}));
}

bool refused(const std::map<std::string, nlohmann::json>& row) {
  return row.at("status").get<std::string>() != "ok";
}

// A refused row (vdb on an open rim that bounds solid) has no measurements; every other row's
// numbers are finite.
TEST_F(CompareSdfBackends, NumbersAreFinite) {
  int measured = 0;
  for (const auto& r : testing::table_rows(*results_, "backends")) {
    if (refused(r)) continue;
    ++measured;
    for (const char* c : {"points", "sign_errors", "build_s", "memory_mib", "qps_1t", "qps_2t",
                          "value_err_max", "value_err_p95", "value_err_mean",
                          "grad_angle_p50_deg", "grad_angle_p95_deg", "grad_angle_mean_deg",
                          "grad_angle_max_deg"}) {
      ASSERT_TRUE(r.count(c)) << c;
      EXPECT_TRUE(r.at(c).is_number() && std::isfinite(r.at(c).get<double>()))
          << r.at("terrain") << " " << r.at("backend") << " " << c << " = " << r.at(c).dump();
    }
    EXPECT_GT(r.at("points").get<int>(), 100) << r.at("terrain");
    EXPECT_GT(r.at("qps_1t").get<double>(), 0.0);
  }
  EXPECT_GT(measured, 0);
}

// heightfield, mesh-exact and embree are exact: against the reference they agree to 1e-6
// (the generated level's reference is the analytic union of the solids it tessellates: below).
TEST_F(CompareSdfBackends, ExactBackendsAgree) {
  for (const auto& r : testing::table_rows(*results_, "backends")) {
    const std::string b = r.at("backend");
    if (b.rfind("vdb", 0) == 0 || r.at("kind") == "scene") continue;  // vdb, vdb-coarse
    EXPECT_LT(r.at("value_err_max").get<double>(), 1e-6) << r.at("terrain") << " " << b;
    EXPECT_LT(r.at("grad_angle_p50_deg").get<double>(), 1e-3) << r.at("terrain") << " " << b;
  }
}

// vdb_signed_distance.h states an error of about one voxel (trilinear grid of near-exact
// distances, far field beyond the band).
TEST_F(CompareSdfBackends, VdbErrorWithinOneVoxel) {
  int vdb_rows = 0;
  for (const auto& r : testing::table_rows(*results_, "backends")) {
    if (r.at("backend") != "vdb" || refused(r) || r.at("kind") == "scene") continue;
    ++vdb_rows;
    const double voxel = r.at("voxel_size").get<double>();
    EXPECT_LT(r.at("value_err_max").get<double>(), voxel) << r.at("terrain") << " " << voxel;
    EXPECT_LT(r.at("value_err_p95").get<double>(), 0.5 * voxel) << r.at("terrain");
  }
  EXPECT_GT(vdb_rows, 0);
}

// Beyond 0.2 m (past the vdb band) vdb-coarse answers from its coarse level set: sdf_factory.h
// states p95 ~1 cm and a max of about half a coarse voxel (at medial surfaces). Measured with
// the 0.2 m coarse voxel, band 0.2-1m: quick terrains max 0.024-0.059 m, p95 0.008-0.023 m;
// the full run's 12 terrains (2026-12-12) max up to 0.0998 m (bridge; boxes 0.096),
// p95 up to 0.051 m (bridge). Bounds of 0.75 and 0.4 coarse voxel leave 2.5x / 3.5x margin
// here and 1.5x / 1.6x on the worst full terrain; answering with the clamped background, a
// grid at the wrong scale or shifted by a voxel breaks them. (Not asserted: 0.1-0.2m, where
// boxes and pits reach 0.27 m, the boxes' 0.1 m columns being thinner than a coarse voxel.)
TEST_F(CompareSdfBackends, VdbCoarseFarErrorWithinACoarseVoxel) {
  ASSERT_TRUE(results_->contains("config"));
  const double coarse_voxel = (*results_)["config"].at("vdb_far_voxel_size").get<double>();
  ASSERT_GT(coarse_voxel, 0.0);
  int far_rows = 0;
  for (const auto& r : testing::table_rows(*results_, "errors_by_band")) {
    if (r.at("backend") != "vdb-coarse" || r.at("band") != "0.2-1m") continue;
    ++far_rows;
    EXPECT_GT(r.at("points").get<int>(), 100) << r.at("terrain");
    EXPECT_LT(r.at("value_err_max").get<double>(), 0.75 * coarse_voxel) << r.at("terrain");
    EXPECT_LT(r.at("value_err_p95").get<double>(), 0.4 * coarse_voxel) << r.at("terrain");
  }
  // One per quick terrain vdb-coarse builds: heightfield and mesh ones alike.
  int refusals = 0;
  for (const auto& r : testing::table_rows(*results_, "backends"))
    refusals += r.at("backend") == "vdb-coarse" && refused(r);
  EXPECT_EQ(far_rows, static_cast<int>((*results_)["config"].at("terrains").size()) - refusals);
}

// Every sloppy and damaged file of tests/common/sloppy_meshes.h, with every backend that takes
// it, against the solid it means (away from its defect); vdb refuses the two whose open rims
// bound solid, in a row that says why.
TEST_F(CompareSdfBackends, SloppyMeshesAgainstTheSolidMeant) {
  const std::vector<std::string>& files = testing::sloppy_file_names();
  const std::set<std::string>& open = testing::open_file_names();
  std::map<std::pair<std::string, std::string>, std::map<std::string, nlohmann::json>> rows;
  for (const auto& r : testing::table_rows(*results_, "backends"))
    if (r.at("kind") == "sloppy-mesh") rows[{r.at("terrain"), r.at("backend")}] = r;
  EXPECT_EQ(rows.size(), files.size() * 4);
  for (const std::string& f : files) {
    for (const std::string b : {"vdb", "vdb-coarse", "mesh-exact", "embree"}) {
      ASSERT_TRUE(rows.count({f, b})) << f << " " << b;
      const auto& r = rows.at({f, b});
      EXPECT_EQ(r.at("reference"), "expected");
      const std::string status = r.at("status");
      if (b.rfind("vdb", 0) == 0 && open.count(f)) {
        EXPECT_EQ(status.rfind("refused: ", 0), 0u) << f << " " << b;
        EXPECT_NE(status.find("needs a closed mesh"), std::string::npos) << status;
        continue;
      }
      ASSERT_EQ(status, "ok") << f << " " << b;
      EXPECT_GT(r.at("points").get<int>(), 1500) << f << " " << b;
      EXPECT_EQ(r.at("sign_errors").get<int>(), 0) << f << " " << b;
    }
  }
}

// The generated MJCF level against the primitives backend (the analytic union): no wrong
// sign beyond 1 mm (vdb: a voxel); outside, the mesh backends are within the tessellation
// (its curved solids are inscribed within 0.5 mm). Inside, primitives' depth is only a lower
// bound where solids overlap, so that band is not compared.
TEST_F(CompareSdfBackends, GeneratedLevelAgainstTheAnalyticUnion) {
  int level_rows = 0;
  for (const auto& r : testing::table_rows(*results_, "backends")) {
    if (r.at("kind") != "scene") continue;
    ++level_rows;
    EXPECT_EQ(r.at("terrain"), "generated-level");
    EXPECT_EQ(r.at("reference"), "primitives");
    ASSERT_EQ(r.at("status"), "ok") << r.at("backend");
    EXPECT_GT(r.at("points").get<int>(), 1000);
    EXPECT_EQ(r.at("sign_errors").get<int>(), 0) << r.at("backend");
  }
  EXPECT_EQ(level_rows, 5);  // primitives, vdb, vdb-coarse, mesh-exact, embree
  int outside_rows = 0;
  for (const auto& r : testing::table_rows(*results_, "errors_by_band")) {
    const std::string b = r.at("backend");
    if (r.at("terrain") != "generated-level" || r.at("band") == "inside") continue;
    if (b != "mesh-exact" && b != "embree" && b != "primitives") continue;
    ++outside_rows;
    EXPECT_GT(r.at("points").get<int>(), 100) << b << " " << r.at("band");
    EXPECT_LT(r.at("value_err_max").get<double>(), 5e-4 + 1e-9) << b << " " << r.at("band");
  }
  EXPECT_EQ(outside_rows, 9);
}

}  // namespace
}  // namespace motionopt::experiments
