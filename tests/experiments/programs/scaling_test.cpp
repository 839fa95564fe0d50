// End-to-end: scaling --quick, then checks on what it wrote (no timing thresholds: the
// machine is shared; only that timings exist, are positive and the fits were made).
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "tests/experiments/programs/program_runner.h"

namespace motionopt::experiments {
namespace {

class Scaling : public testing::QuickRun<Scaling> {
 public:
  static constexpr const char* kProgram = "scaling";
  static constexpr const char* kExe = SCALING_EXE;
};

TEST_F(Scaling, RunsAndWritesEveryFile) {
  ASSERT_EQ(exit_code_, 0) << testing::log_of(*out_);
  testing::expect_files(*out_, {"results.json", "results.md", "frames.csv", "points.csv",
                                "terrain_size.csv", "fits.csv"});
}

TEST_F(Scaling, TimingsArePositiveAndFinite) {
  for (const std::string table : {"frames", "points", "terrain_size"}) {
    testing::expect_all_finite(*results_, table, {"sec_per_iter", "ns_per_point", "total_start"});
    EXPECT_FALSE(testing::table_rows(*results_, table).empty()) << table;
    for (const auto& r : testing::table_rows(*results_, table)) {
      EXPECT_GT(r.at("sec_per_iter").get<double>(), 0.0) << table;
    }
  }
  testing::expect_all_finite(*results_, "fits", {"exponent"});
  EXPECT_TRUE(std::isfinite((*results_)["peak_rss_mib"].get<double>()));
}

// The loss does not depend on the thread count (bit-identical evaluation).
TEST_F(Scaling, LossIsTheSameForEveryThreadCount) {
  std::map<std::pair<std::string, int>, std::set<double>> totals;
  for (const auto& r : testing::table_rows(*results_, "frames")) {
    totals[{r.at("backend"), r.at("frames")}].insert(r.at("total_start").get<double>());
  }
  ASSERT_FALSE(totals.empty());
  for (const auto& [key, values] : totals) {
    EXPECT_EQ(values.size(), 1u) << key.first << " " << key.second;
  }
}

TEST_F(Scaling, CoversEveryBackendAndSweep) {
  std::set<std::string> backends, sweeps;
  for (const auto& r : testing::table_rows(*results_, "frames")) backends.insert(r.at("backend"));
  for (const auto& r : testing::table_rows(*results_, "fits")) sweeps.insert(r.at("sweep"));
  EXPECT_EQ(backends, (std::set<std::string>{"heightfield", "vdb", "embree", "mesh-exact"}));
  EXPECT_EQ(sweeps, (std::set<std::string>{"frames", "points", "terrain_size"}));
}

// The mesh sweep runs vdb with both far fields on the same meshes; the coarse grid is counted.
TEST_F(Scaling, MeshSweepHasVdbWithTheExactAndTheCoarseFarField) {
  std::map<std::string, std::set<double>> sizes;                 // backend -> triangles
  std::map<std::pair<std::string, std::string>, double> memory;  // (terrain, backend) -> MiB
  for (const auto& r : testing::table_rows(*results_, "terrain_size")) {
    if (r.at("size_unit") != "triangles") continue;
    sizes[r.at("backend")].insert(r.at("terrain_size").get<double>());
    memory[{r.at("terrain"), r.at("backend")}] = r.at("memory_mib").get<double>();
  }
  ASSERT_EQ(sizes.size(), 3u);
  EXPECT_EQ(sizes["vdb-coarse"], sizes["vdb"]);
  EXPECT_EQ(sizes["vdb-coarse"], sizes["embree"]);
  for (const auto& [key, mib] : memory) {
    if (key.second != "vdb-coarse") continue;
    EXPECT_GT(mib, memory.at({key.first, "vdb"})) << key.first;
  }
  bool fitted = false;
  for (const auto& r : testing::table_rows(*results_, "fits"))
    fitted |= r.at("sweep") == "terrain_size" && r.at("backend") == "vdb-coarse";
  EXPECT_TRUE(fitted);
}

}  // namespace
}  // namespace motionopt::experiments
