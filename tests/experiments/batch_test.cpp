#include "experiments/app/batch.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "io/atomic_file.h"
#include "io/file_lock.h"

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

nlohmann::json read_summary(const fs::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);  // throws on a torn file
}

// What a run killed between its two writes leaves (output without summary), what a writer
// killed before its rename leaves (mkstemp temporaries), and both are put right on rerun.
TEST(BatchTest, RerunRedoesAClipKilledBetweenItsWritesAndRemovesTemporaries) {
  const fs::path dir = fresh_dir("motionopt_batch_test_killed");
  const BatchPlan plan = plan_batch(six_clips(), dir.string(), {0, 1}, ".pkl");
  fs::create_directories(dir);
  std::ofstream(plan.all[0].output_path) << "motion";  // no summary: killed in between
  const std::string stale_output = (dir / ".clip1_opt.pkl.tmp-Xy12Zq").string();
  const std::string stale_summary = (dir / ".clip2_opt.summary.json.tmp-Ab34Cd").string();
  const std::string stale_batch = (dir / ".batch_summary.json.tmp-Ef56Gh").string();
  for (const std::string& f : {stale_output, stale_summary, stale_batch}) std::ofstream(f) << "{";
  EXPECT_FALSE(clip_done(plan.all[0]));
  EXPECT_EQ(collect_batch_summary(plan)["clips"][0]["status"], "pending");

  CountingRunner runner;
  const BatchResult r = run_batch(plan, std::ref(runner), {});
  EXPECT_EQ(r.optimized, 5);
  EXPECT_EQ(r.failed, 1);  // clip3, as always
  EXPECT_EQ(runner.runs["/clips/clip0.pkl"], 1);
  EXPECT_FALSE(fs::exists(stale_output));
  EXPECT_FALSE(fs::exists(stale_summary));
  write_batch_summary(plan, (dir / "batch_summary.json").string());
  EXPECT_FALSE(fs::exists(stale_batch));
  EXPECT_EQ(read_summary(dir / "batch_summary.json")["done"], 5);
}

TEST(BatchTest, ClipLockedByAnotherProcessIsLeftToIt) {
  const fs::path dir = fresh_dir("motionopt_batch_test_busy");
  const BatchPlan plan = plan_batch(six_clips(), dir.string(), {0, 1}, ".pkl");
  fs::create_directories(plan.lock_dir);
  CountingRunner runner;
  BatchResult r;
  {
    const FileLock running_elsewhere(plan.all[1].lock_path);
    r = run_batch(plan, std::ref(runner), {});
  }
  EXPECT_EQ(r.busy, 1);
  EXPECT_EQ(r.outcomes[1].status, ClipStatus::kBusy);
  EXPECT_EQ(runner.runs.count("/clips/clip1.pkl"), 0u);
  EXPECT_EQ(r.optimized, 4);
  // Once its holder is gone the clip runs.
  EXPECT_EQ(run_batch(plan, std::ref(runner), {}).optimized, 1);
  EXPECT_EQ(runner.runs["/clips/clip1.pkl"], 1);
}

// A shard that ends while another one is writing the summary waits for it and then sees
// the other's clips and its own: the merge is collect + write under one lock.
TEST(BatchTest, SummaryWrittenWhileAnotherShardHoldsTheLockSeesEveryClip) {
  const fs::path dir = fresh_dir("motionopt_batch_test_summary_lock");
  const std::vector<ManifestEntry> manifest = {{"a.pkl", 1}, {"b.pkl", 1}};
  const BatchPlan first = plan_batch(manifest, dir.string(), {0, 2}, ".pkl");
  const BatchPlan second = plan_batch(manifest, dir.string(), {1, 2}, ".pkl");
  const auto finish = [](const ClipTask& task) {
    write_file_atomically(task.output_path, "motion");
    write_file_atomically(task.summary_path, R"({"after": {"TOTAL": 1.0}})");
  };
  const std::string summary = (dir / "batch_summary.json").string();
  fs::create_directories(first.lock_dir);
  finish(first.all[0]);
  std::thread writer;
  {
    // The first shard is in the middle of its merge: it has collected, b was not done yet...
    const FileLock first_merging((fs::path(first.lock_dir) / "batch_summary.lock").string());
    const nlohmann::json collected_before_b = collect_batch_summary(first);
    EXPECT_EQ(collected_before_b["done"], 1);
    // ...then the second shard finishes b and merges.
    finish(second.all[1]);
    writer = std::thread([&] { write_batch_summary(second, summary); });
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    EXPECT_FALSE(fs::exists(summary));  // the second waits for the first
    write_file_atomically(summary, collected_before_b.dump());
  }
  writer.join();
  const nlohmann::json merged = read_summary(summary);
  EXPECT_EQ(merged["done"], 2);
  EXPECT_TRUE(merged["all_succeeded"].get<bool>());
}

// Many shards of many clips ending at once: every summary written is whole, and the last
// one lists every clip.
TEST(BatchTest, ShardsEndingAtOnceNeverTearOrLoseTheSummary) {
  constexpr int kShards = 4, kClips = 80, kRounds = 4;
  std::vector<ManifestEntry> manifest;
  for (int i = 0; i < kClips; ++i) manifest.push_back({"c" + std::to_string(i) + ".pkl", 1.0});
  for (int round = 0; round < kRounds; ++round) {
    const fs::path dir = fresh_dir("motionopt_batch_test_summary_race");
    const std::string summary = (dir / "batch_summary.json").string();
    std::atomic<int> waiting{kShards};
    std::vector<std::thread> shards;
    for (int s = 0; s < kShards; ++s) {
      shards.emplace_back([&, s] {
        const BatchPlan plan = plan_batch(manifest, dir.string(), {s, kShards}, ".pkl");
        const ClipRunner runner = [&](const ClipTask& task) {
          // The shard's last clip lands while the other shards are merging.
          if (task.index == plan.shard.end - 1) {
            --waiting;
            while (waiting.load() > 0) std::this_thread::yield();
          }
          write_file_atomically(task.output_path, "motion");
          write_file_atomically(task.summary_path, R"({"after": {"TOTAL": 1.0}})");
          return ClipOutcome{ClipStatus::kOptimized, "", 0.0};
        };
        run_batch(plan, runner, {});
        write_batch_summary(plan, summary);
        EXPECT_NO_THROW(read_summary(summary));
      });
    }
    for (std::thread& t : shards) t.join();
    const nlohmann::json merged = read_summary(summary);
    EXPECT_EQ(merged["done"], kClips) << "round " << round;
    for (const auto& entry : fs::directory_iterator(dir))
      EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << entry.path();
  }
}

}  // namespace
}  // namespace motionopt
