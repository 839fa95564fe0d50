// End-to-end: compare_sdf_backends --quick, then checks on what it wrote.
#include <set>

#include <gtest/gtest.h>

#include "tests/experiments/programs/program_runner.h"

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
  EXPECT_EQ(kinds, (std::set<std::string>{"heightfield", "mesh"}));
  EXPECT_EQ(backends, (std::set<std::string>{"heightfield", "vdb", "vdb-coarse", "mesh-exact", "embree"}));
}

TEST_F(CompareSdfBackends, NumbersAreFinite) {
  testing::expect_all_finite(*results_, "backends",
                             {"points", "build_s", "memory_mib", "qps_1t", "qps_2t",
                              "value_err_max", "value_err_p95", "value_err_mean",
                              "grad_angle_p50_deg", "grad_angle_p95_deg", "grad_angle_mean_deg",
                              "grad_angle_max_deg"});
  for (const auto& r : testing::table_rows(*results_, "backends")) {
    EXPECT_GT(r.at("points").get<int>(), 100) << r.at("terrain");
    EXPECT_GT(r.at("qps_1t").get<double>(), 0.0);
  }
}

// heightfield, mesh-exact and embree are exact: against the reference they agree to 1e-6.
TEST_F(CompareSdfBackends, ExactBackendsAgree) {
  for (const auto& r : testing::table_rows(*results_, "backends")) {
    const std::string b = r.at("backend");
    if (b.rfind("vdb", 0) == 0) continue;  // vdb, vdb-coarse
    EXPECT_LT(r.at("value_err_max").get<double>(), 1e-6) << r.at("terrain") << " " << b;
    EXPECT_LT(r.at("grad_angle_p50_deg").get<double>(), 1e-3) << r.at("terrain") << " " << b;
  }
}

// vdb_signed_distance.h states an error of about one voxel (trilinear grid of near-exact
// distances, far field beyond the band).
TEST_F(CompareSdfBackends, VdbErrorWithinOneVoxel) {
  int vdb_rows = 0;
  for (const auto& r : testing::table_rows(*results_, "backends")) {
    if (r.at("backend") != "vdb") continue;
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
  // One per quick terrain: heightfield and mesh ones alike.
  EXPECT_EQ(far_rows, static_cast<int>((*results_)["config"].at("terrains").size()));
}

}  // namespace
}  // namespace motionopt::experiments
