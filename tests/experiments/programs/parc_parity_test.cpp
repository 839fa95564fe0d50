// End-to-end: parc_parity --quick on the shared PARC cases, then checks on what it wrote.
#include <filesystem>
#include <set>

#include <gtest/gtest.h>

#include "tests/experiments/programs/program_runner.h"

namespace motionopt::experiments {
namespace {

class ParcParity : public testing::QuickRun<ParcParity> {
 public:
  static constexpr const char* kProgram = "parc_parity";
  static constexpr const char* kExe = PARC_PARITY_EXE;
};

TEST_F(ParcParity, RunsEverySharedCase) {
  ASSERT_EQ(exit_code_, 0) << testing::log_of(*out_);
  testing::expect_files(*out_, {"results.json", "results.md", "terms.csv", "gradients.csv",
                                "outcome.csv"});
  std::set<std::string> cases;
  for (const auto& r : testing::table_rows(*results_, "outcome")) cases.insert(r.at("case"));
  EXPECT_TRUE(cases.count("sfu") && cases.count("teaser")) << results_->dump(1).substr(0, 500);
}

TEST_F(ParcParity, NumbersAreFinite) {
  testing::expect_all_finite(*results_, "terms", {"ours", "parc", "abs_diff", "rel_diff"});
  testing::expect_all_finite(*results_, "gradients",
                             {"norm_ours", "norm_parc", "rel_diff", "max_abs_diff"});
  testing::expect_all_finite(*results_, "outcome",
                             {"total_start", "total_ours", "total_parc", "root_pos_max_diff_m",
                              "sec_per_iter_ours"});
}

// PARC is float32: terms agree to 1e-3 relative (or 1e-5 absolute for terms near zero).
TEST_F(ParcParity, TermsMatchPARC) {
  const auto rows = testing::table_rows(*results_, "terms");
  ASSERT_GE(rows.size(), 20u);
  for (const auto& r : rows) {
    const double parc = r.at("parc"), diff = r.at("abs_diff");
    EXPECT_LE(diff, 1e-3 * std::max(std::abs(parc), 1e-2))
        << r.at("case") << " " << r.at("point") << " " << r.at("term");
  }
}

TEST_F(ParcParity, GradientsMatchPARC) {
  const auto rows = testing::table_rows(*results_, "gradients");
  ASSERT_GE(rows.size(), 6u);
  for (const auto& r : rows) {
    EXPECT_LT(r.at("rel_diff").get<double>(), 1e-2)
        << r.at("case") << " " << r.at("point") << " " << r.at("block");
  }
}

TEST_F(ParcParity, OptimizationEndsWherePARCEnds) {
  for (const auto& r : testing::table_rows(*results_, "outcome")) {
    const double ours = r.at("total_ours"), parc = r.at("total_parc");
    EXPECT_LT(ours, r.at("total_start").get<double>()) << r.at("case");
    EXPECT_NEAR(ours, parc, 0.02 * parc) << r.at("case");
    EXPECT_LT(r.at("root_pos_max_diff_m").get<double>(), 0.01) << r.at("case");
  }
}

// Reproducibility: a second run on one thread computes the same numbers as the first run on
// all threads (timing columns aside), as make_manifest.py --compare judges it.
TEST_F(ParcParity, SameNumbersOnOneThread) {
  if (!std::filesystem::exists("/usr/bin/python3")) GTEST_SKIP() << "no /usr/bin/python3";
  ASSERT_EQ(exit_code_, 0);
  const std::string base = testing::output_dir("parc_parity_determinism");
  ASSERT_EQ(testing::run_program(PARC_PARITY_EXE, "--threads 1", base + "/b/parc_parity"), 0);
  std::filesystem::create_directories(base + "/a");
  std::filesystem::copy(*out_, base + "/a/parc_parity");
  const std::string cmd = "/usr/bin/python3 '" + std::string(MOTIONOPT_SCRIPTS_DIR) +
                          "/make_manifest.py' --compare '" + base + "/a' '" + base + "/b'";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
}

}  // namespace
}  // namespace motionopt::experiments
