// End-to-end: nonheightfield_terrain --quick, then checks on what it wrote.
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "tests/experiments/programs/program_runner.h"
#include "tests/experiments/programs/sloppy_file_names.h"

namespace motionopt::experiments {
namespace {

class NonheightfieldTerrain : public testing::QuickRun<NonheightfieldTerrain> {
 public:
  static constexpr const char* kProgram = "nonheightfield_terrain";
  static constexpr const char* kExe = NONHEIGHTFIELD_TERRAIN_EXE;

 protected:
  // summary rows by (terrain, backend)
  static std::map<std::pair<std::string, std::string>, std::map<std::string, nlohmann::json>>
  by_scene() {
    std::map<std::pair<std::string, std::string>, std::map<std::string, nlohmann::json>> m;
    for (const auto& r : testing::table_rows(*results_, "summary")) {
      m[{r.at("terrain"), r.at("backend")}] = r;
    }
    return m;
  }
};

const std::vector<std::string> kOverhangs = {"ledge", "tunnel", "bridge-under"};
const std::vector<std::string> kMeshBackends = {"vdb", "embree"};

TEST_F(NonheightfieldTerrain, RunsAndWritesEveryFile) {
  ASSERT_EQ(exit_code_, 0) << testing::log_of(*out_);
  testing::expect_files(*out_, {"results.json", "results.md", "summary.csv", "per_frame.csv"});
  const auto rows = by_scene();
  for (const auto& t : kOverhangs) {
    for (const auto& b : {"heightfield-envelope", "vdb", "embree"}) {
      EXPECT_TRUE(rows.count({t, b})) << t << " " << b;
    }
  }
}

TEST_F(NonheightfieldTerrain, NumbersAreFinite) {
  testing::expect_all_finite(*results_, "summary",
                             {"penetration_before", "penetration_after", "max_depth_before",
                              "max_depth_after", "contact_gap_before", "contact_gap_after",
                              "sliding_before", "sliding_after", "total_start", "total_final"});
  testing::expect_all_finite(*results_, "per_frame", {"penetration_before", "penetration_after"});
}

// The mesh backends see the real shape: penetration (judged on the true mesh) mostly gone.
TEST_F(NonheightfieldTerrain, MeshBackendsRemovePenetration) {
  const auto rows = by_scene();
  for (const auto& t : kOverhangs) {
    for (const auto& b : kMeshBackends) {
      const auto& r = rows.at({t, b});
      const double before = r.at("penetration_before"), after = r.at("penetration_after");
      EXPECT_GT(before, 1.0) << t;  // the input is lowered into the ground on purpose
      EXPECT_LT(after, 0.01 * before) << t << " " << b;
      EXPECT_LT(r.at("max_depth_after").get<double>(), 0.005) << t << " " << b;
      EXPECT_LT(r.at("total_final").get<double>(), r.at("total_start").get<double>());
    }
  }
}

// The upper envelope fills the space under the overhang: its result ends worse on the true
// mesh (more penetration, or feet lifted off the real floor), while on the bridge deck (which
// a heightfield represents) it matches the mesh backends.
TEST_F(NonheightfieldTerrain, HeightfieldEnvelopeGoesWrongUnderOverhangs) {
  const auto rows = by_scene();
  for (const auto& t : kOverhangs) {
    const auto& env = rows.at({t, "heightfield-envelope"});
    const auto& mesh = rows.at({t, "embree"});
    const bool more_penetration =
        env.at("penetration_after").get<double>() > 2.0 * mesh.at("penetration_after").get<double>();
    const bool lifted_contacts =
        env.at("contact_gap_after").get<double>() > 5.0 * mesh.at("contact_gap_after").get<double>();
    EXPECT_TRUE(more_penetration || lifted_contacts) << t;
  }
  const auto& env = rows.at({"bridge-deck", "heightfield-envelope"});
  const auto& mesh = rows.at({"bridge-deck", "embree"});
  EXPECT_NEAR(env.at("penetration_after").get<double>(), mesh.at("penetration_after").get<double>(),
              1e-3);
}

// The same walk on every sloppy and damaged file and on the generated level, optimized with
// the exact backends (quick: embree, and primitives on the level) and judged against the
// answer expected there: penetration mostly gone, except where the walk crosses the box's
// missing face (the backends read the solid cut near the hole's plane, with distances to the
// faces that are there, so the feet find no surface to stand on; measured 78.8 -> 29.5).
TEST_F(NonheightfieldTerrain, OptimizesOnSloppyFilesAndTheGeneratedLevel) {
  const auto rows = by_scene();
  std::vector<std::pair<std::string, std::string>> runs;
  for (const std::string& file : testing::sloppy_file_names()) runs.emplace_back(file, "embree");
  runs.emplace_back("generated level (12 rubble solids)", "primitives");
  runs.emplace_back("generated level (12 rubble solids)", "embree");
  for (const auto& [terrain, backend] : runs) {
    ASSERT_TRUE(rows.count({terrain, backend})) << terrain << " " << backend;
    const auto& r = rows.at({terrain, backend});
    const double before = r.at("penetration_before"), after = r.at("penetration_after");
    EXPECT_GT(before, 1.0) << terrain;  // lowered into the surface on purpose
    EXPECT_LT(r.at("total_final").get<double>(), r.at("total_start").get<double>()) << terrain;
    if (terrain == "a closed mesh with one face missing") {
      EXPECT_LT(after, 0.6 * before) << backend;
      continue;
    }
    EXPECT_LT(after, 0.01 * before) << terrain << " " << backend;
    EXPECT_LT(r.at("max_depth_after").get<double>(), 0.02) << terrain << " " << backend;
    EXPECT_LT(r.at("contact_gap_after").get<double>(), 0.01) << terrain << " " << backend;
  }
}

// The signs table: every mesh backend on every sloppy and damaged file and on the generated
// level, off the surface and away from each file's defect.
TEST_F(NonheightfieldTerrain, SignsTableHasNoWrongSign) {
  const std::set<std::string>& open = testing::open_file_names();
  std::vector<std::string> terrains = testing::sloppy_file_names();
  terrains.push_back("generated level (12 rubble solids)");
  std::map<std::pair<std::string, std::string>, std::map<std::string, nlohmann::json>> rows;
  for (const auto& r : testing::table_rows(*results_, "signs"))
    rows[{r.at("terrain"), r.at("backend")}] = r;
  const double voxel = 0.05;  // the program's default
  for (const std::string& t : terrains) {
    for (const std::string b : {"embree", "mesh-exact", "vdb"}) {
      ASSERT_TRUE(rows.count({t, b})) << t << " " << b;
      const auto& r = rows.at({t, b});
      const std::string status = r.at("status");
      if (b == "vdb" && open.count(t)) {  // an open rim that bounds solid: flood fill leaks
        EXPECT_EQ(status.rfind("refused", 0), 0u) << t;
        continue;
      }
      ASSERT_EQ(status, "ok") << t << " " << b;
      EXPECT_GT(r.at("points").get<int>(), 1000) << t << " " << b;
      EXPECT_GT(r.at("inside").get<int>(), 50) << t << " " << b;
      EXPECT_EQ(r.at("sign_errors").get<int>(), 0) << t << " " << b;
      const bool level = t.rfind("generated level", 0) == 0;
      // The level's curved solids are inscribed within 0.5 mm; vdb: within 1.5 voxels.
      const double bound = b == "vdb" ? 1.5 * voxel : level ? 5e-4 + 1e-9 : 1e-9;
      EXPECT_LT(r.at("outside_max_error").get<double>(), bound) << t << " " << b;
    }
  }
}

}  // namespace
}  // namespace motionopt::experiments
