#include "experiments/programs/experiment_output.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "tests/experiments/programs/program_runner.h"

namespace motionopt::experiments {
namespace {

Table small_table() {
  Table t{"demo", "Demo", {"name", "count", "value", "seconds"}, {"seconds"}};
  t.add_row({std::string("a,b"), std::int64_t{3}, 0.25, 1.5});
  t.add_row({std::string("plain"), std::int64_t{-1}, std::nan(""), 2.0});
  return t;
}

TEST(ExperimentTable, RejectsRowOfWrongWidth) {
  Table t{"demo", "", {"a", "b"}};
  EXPECT_THROW(t.add_row({1.0}), std::invalid_argument);
  EXPECT_NO_THROW(t.add_row({1.0, 2.0}));
}

TEST(ExperimentTable, CsvQuotesAndKeepsFullPrecision) {
  Table t{"demo", "", {"s", "x"}};
  t.add_row({std::string("say \"hi\", world"), 0.1});
  EXPECT_EQ(t.to_csv(), "s,x\n\"say \"\"hi\"\", world\",0.10000000000000001\n");
}

TEST(ExperimentTable, MarkdownHasHeaderSeparatorAndRows) {
  const std::string md = small_table().to_markdown();
  EXPECT_NE(md.find("### Demo"), std::string::npos);
  EXPECT_NE(md.find("| name | count | value | seconds |"), std::string::npos);
  EXPECT_NE(md.find("| --- | --- | --- | --- |"), std::string::npos);
  EXPECT_NE(md.find("| plain | -1 | nan | 2 |"), std::string::npos);
}

TEST(ExperimentTable, JsonWritesNonFiniteAsStrings) {
  const auto j = small_table().to_json();
  EXPECT_EQ(j["rows"][0][2].get<double>(), 0.25);
  EXPECT_EQ(j["rows"][1][2].get<std::string>(), "nan");
  EXPECT_EQ(j["timing_columns"][0], "seconds");
}

TEST(ExperimentOutput, WriteResultsWritesEveryFile) {
  const std::string out = testing::output_dir("experiment_output_test");
  write_results(out, "demo_program", {{"quick", true}}, {small_table()}, "a note");
  testing::expect_files(out, {"results.json", "results.md", "demo.csv", "demo.md"});
  const auto j = testing::load_results(out);
  EXPECT_EQ(j["program"], "demo_program");
  EXPECT_EQ(j["config"]["quick"], true);
  EXPECT_EQ(testing::table_rows(j, "demo").size(), 2u);
}

TEST(ExperimentOutput, RunReportingErrorsPassesTheExitCodeOrReportsTheThrow) {
  EXPECT_EQ(run_reporting_errors("prog", [] { return 3; }), 3);
  ::testing::internal::CaptureStderr();
  const int code =
      run_reporting_errors("prog", []() -> int { throw std::runtime_error("bad field"); });
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, 1);
  EXPECT_EQ(err, "prog: bad field\n");
}

TEST(PowerFit, RecoversExponentAndCoefficient) {
  std::vector<double> x, y;
  for (double v : {10.0, 100.0, 1000.0, 5000.0}) {
    x.push_back(v);
    y.push_back(3.0 * std::pow(v, 1.5));
  }
  x.push_back(-1.0);  // skipped
  y.push_back(1.0);
  const PowerFit fit = fit_power_law(x, y);
  EXPECT_EQ(fit.points, 4);
  EXPECT_NEAR(fit.exponent, 1.5, 1e-12);
  EXPECT_NEAR(fit.coefficient, 3.0, 1e-9);
}

TEST(Percentile, InterpolatesBetweenOrderedValues) {
  EXPECT_DOUBLE_EQ(percentile({4.0, 1.0, 3.0, 2.0}, 50), 2.5);
  EXPECT_DOUBLE_EQ(percentile({4.0, 1.0, 3.0, 2.0}, 100), 4.0);
  EXPECT_DOUBLE_EQ(percentile({4.0, 1.0, 3.0, 2.0}, 0), 1.0);
  EXPECT_TRUE(std::isnan(percentile({}, 50)));
}

TEST(ThreadLimit, ConstructsAndReleases) {
  ThreadLimit unlimited(0);
  ThreadLimit one(1);
  SUCCEED();
}

// make_manifest.py --compare: equal apart from timing columns passes, a changed value fails.
TEST(MakeManifest, CompareIgnoresOnlyTimingColumns) {
  if (!std::filesystem::exists("/usr/bin/python3")) GTEST_SKIP() << "no /usr/bin/python3";
  const std::string base = testing::output_dir("make_manifest_test");
  Table a = small_table();
  Table b = small_table();
  std::get<double>(b.rows[0][3]) = 99.0;  // timing column
  Table c = small_table();
  std::get<double>(c.rows[0][2]) = 0.5;  // value column
  write_results(base + "/a/prog", "prog", {}, {a});
  write_results(base + "/b/prog", "prog", {}, {b});
  write_results(base + "/c/prog", "prog", {}, {c});
  const std::string script = std::string(MOTIONOPT_SCRIPTS_DIR) + "/make_manifest.py";
  auto compare = [&](const std::string& x, const std::string& y) {
    const std::string cmd = "/usr/bin/python3 '" + script + "' --compare '" + base + "/" + x +
                            "' '" + base + "/" + y + "' > /dev/null";
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  EXPECT_EQ(compare("a", "b"), 0);
  EXPECT_EQ(compare("a", "c"), 1);

  const std::string manifest_cmd = "/usr/bin/python3 '" + script + "' --results '" + base +
                                   "/a' > /dev/null";
  ASSERT_EQ(std::system(manifest_cmd.c_str()), 0);
  std::ifstream in(base + "/a/manifest.json");
  const auto manifest = nlohmann::json::parse(in);
  EXPECT_TRUE(manifest.contains("git"));
  EXPECT_TRUE(manifest.contains("machine"));
  EXPECT_EQ(manifest["programs"]["prog"]["results_digest"].get<std::string>().size(), 64u);
}

}  // namespace
}  // namespace motionopt::experiments
