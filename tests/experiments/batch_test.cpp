#include "experiments/app/batch.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <stdexcept>

namespace motionopt {
namespace {
namespace fs = std::filesystem;

std::vector<ManifestEntry> six_clips() {
  std::vector<ManifestEntry> m;
  for (int i = 0; i < 6; ++i) m.push_back({"/clips/clip" + std::to_string(i) + ".pkl", 1.0});
  return m;
}

struct CountingRunner {
  std::mutex mutex;
  std::map<std::string, int> runs;
  ClipOutcome operator()(const ClipTask& task) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      ++runs[task.entry.file];
    }
    if (task.entry.file.find("clip3") != std::string::npos)
      throw std::runtime_error("clip3.pkl: truncated pickle at byte 7");
    std::ofstream(task.output_path) << "motion";
    std::ofstream(task.summary_path) << R"({"before": {"TOTAL": 2.0}, "after": {"TOTAL": 1.0}})";
    return {ClipStatus::kOptimized, "", 0.0};
  }
};

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  return dir;
}

TEST(BatchTest, NamesAreUniqueAndAgreeAcrossShards) {
  std::vector<ManifestEntry> m = {{"a/walk.pkl", 1}, {"b/walk.pkl", 1}, {"run.json", 1}};
  const BatchPlan p0 = plan_batch(m, "/out", {0, 2}, ".pkl");
  const BatchPlan p1 = plan_batch(m, "/out", {1, 2}, ".pkl");
  EXPECT_EQ(p0.all[0].name, "walk_0_opt");
  EXPECT_EQ(p0.all[1].name, "walk_1_opt");
  EXPECT_EQ(p0.all[2].output_path, "/out/run_opt.pkl");
  EXPECT_EQ(p1.all[1].output_path, p0.all[1].output_path);
  EXPECT_EQ(p0.shard.begin, 0);
  EXPECT_EQ(p0.shard.end, p1.shard.begin);
  EXPECT_EQ(p1.shard.end, 3);
}

TEST(BatchTest, ThreeShardsRunEveryGoodClipOnceAndRecordTheBadOne) {
  const fs::path dir = fresh_dir("motionopt_batch_test_shards");
  CountingRunner runner;
  int failed = 0;
  for (int shard = 0; shard < 3; ++shard) {
    const BatchPlan plan = plan_batch(six_clips(), dir.string(), {shard, 3}, ".pkl");
    BatchRunOptions options;
    options.jobs = 2;
    const BatchResult r = run_batch(plan, std::ref(runner), options);
    EXPECT_EQ(r.outcomes.size(), 2u);
    failed += r.failed;
    write_batch_summary(plan, (dir / "batch_summary.json").string());
  }
  EXPECT_EQ(failed, 1);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(runner.runs["/clips/clip" + std::to_string(i) + ".pkl"], 1);

  std::ifstream in(dir / "batch_summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["done"], 5);
  EXPECT_EQ(summary["failed"], 1);
  EXPECT_FALSE(summary["all_succeeded"].get<bool>());
  EXPECT_EQ(summary["clips"][3]["status"], "failed");
  EXPECT_NE(summary["clips"][3]["error"].get<std::string>().find("truncated"), std::string::npos);
  EXPECT_DOUBLE_EQ(summary["clips"][0]["after"]["TOTAL"].get<double>(), 1.0);

  // A rerun skips what is done and retries only the failed clip.
  const BatchPlan all = plan_batch(six_clips(), dir.string(), {0, 1}, ".pkl");
  const BatchResult again = run_batch(all, std::ref(runner), {});
  EXPECT_EQ(again.skipped, 5);
  EXPECT_EQ(again.failed, 1);
  EXPECT_EQ(runner.runs["/clips/clip0.pkl"], 1);
  EXPECT_EQ(runner.runs["/clips/clip3.pkl"], 2);

  // --force reruns everything.
  BatchRunOptions force;
  force.force = true;
  EXPECT_EQ(run_batch(all, std::ref(runner), force).optimized, 5);
  EXPECT_EQ(runner.runs["/clips/clip0.pkl"], 2);
}

TEST(BatchTest, RunnerThatWritesNothingIsAFailure) {
  const fs::path dir = fresh_dir("motionopt_batch_test_nothing");
  const BatchPlan plan = plan_batch({{"x.pkl", 1}}, dir.string(), {0, 1}, ".pkl");
  const BatchResult r =
      run_batch(plan, [](const ClipTask&) { return ClipOutcome{ClipStatus::kOptimized, "", 0.0}; }, {});
  EXPECT_EQ(r.failed, 1);
  EXPECT_TRUE(fs::exists(plan.all[0].failed_path));
}

}  // namespace
}  // namespace motionopt
