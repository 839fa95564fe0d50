// motionopt batch end to end: 6 clips, one corrupt, run as 3 shards; then a rerun.
#include <gtest/gtest.h>

#include <map>
#include <regex>

#include "cli_runner.h"

namespace motionopt {
namespace {
using namespace motionopt::testing;
namespace fs = std::filesystem;

// "[k/n] FILE: STATUS ..." lines of a batch run's stderr, by file.
std::map<std::string, std::string> clip_lines(const CliResult& r) {
  std::map<std::string, std::string> out;
  const std::regex line(R"(^\[\d+/\d+\] (.*): (optimized|skipped|failed).*$)");
  for (const std::string& l : r.err_lines()) {
    std::smatch m;
    if (std::regex_match(l, m, line)) out[fs::path(m[1].str()).filename().string()] += m[2].str() + ";";
  }
  return out;
}

TEST(BatchCommandTest, ThreeShardsSixClipsOneCorruptThenResume) {
  const fs::path dir = test_dir();
  ASSERT_EQ(run_cli({"example", "--out-dir", (dir / "a").string(), "--seed", "1"}).exit_code, 0);
  ASSERT_EQ(run_cli({"example", "--out-dir", (dir / "b").string(), "--seed", "2"}).exit_code, 0);
  std::ofstream(dir / "b/clips/walk_seed22.pkl", std::ios::trunc) << "\x80\x04not a pickle";
  std::ofstream manifest(dir / "manifest.yaml");
  manifest << "motions:\n";
  for (const char* c : {"a/clips/walk_seed11.pkl", "a/clips/walk_seed12.pkl",
                        "a/clips/walk_seed13.pkl", "b/clips/walk_seed21.pkl",
                        "b/clips/walk_seed22.pkl", "b/clips/walk_seed23.pkl"})
    manifest << "  - {file: " << c << ", weight: 1.0}\n";
  manifest.close();
  const fs::path out = dir / "out";
  auto batch = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = {"batch", "--manifest", (dir / "manifest.yaml").string(),
                                     "--config", (dir / "a/example.yaml").string(), "--out-dir",
                                     out.string(), "--jobs", "2", "--set", "num_iters=5"};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_cli(args);
  };

  std::map<std::string, std::string> seen;
  int failed_shards = 0;
  for (int shard = 0; shard < 3; ++shard) {
    const CliResult r = batch({"--shard", std::to_string(shard) + "/3"});
    failed_shards += r.exit_code != 0;
    for (const auto& [file, status] : clip_lines(r)) seen[file] += status;
  }
  EXPECT_EQ(failed_shards, 1);  // the corrupt clip's shard (clips 4-5)
  ASSERT_EQ(seen.size(), 6u);
  for (const auto& [file, status] : seen)
    EXPECT_EQ(status, file == "walk_seed22.pkl" ? "failed;" : "optimized;") << file;

  const nlohmann::json summary = read_json(out / "batch_summary.json");
  EXPECT_EQ(summary["num_clips"], 6);
  EXPECT_EQ(summary["done"], 5);
  EXPECT_EQ(summary["failed"], 1);
  EXPECT_FALSE(summary["all_succeeded"].get<bool>());
  for (const auto& clip : summary["clips"]) {
    if (clip["index"] == 4) {
      EXPECT_EQ(clip["status"], "failed");
      EXPECT_NE(clip["error"].get<std::string>().find("walk_seed22.pkl"), std::string::npos)
          << clip["error"];
    } else {
      EXPECT_EQ(clip["status"], "done") << clip;
      EXPECT_LT(clip["after"]["TOTAL"].get<double>(), clip["before"]["TOTAL"].get<double>());
      EXPECT_TRUE(clip["after"].contains("PENETRATION_LOSS"));
      EXPECT_GT(clip["seconds"].get<double>(), 0.0);
    }
  }

  // Rerun without a shard, through SLURM's variables for one task: the done clips are
  // skipped, the corrupt one fails again.
  const auto mtime = fs::last_write_time(out / "walk_seed11_opt.pkl");
  const CliResult again = batch({});
  EXPECT_EQ(again.exit_code, 1);
  for (const auto& [file, status] : clip_lines(again))
    EXPECT_EQ(status, file == "walk_seed22.pkl" ? "failed;" : "skipped;") << file;
  EXPECT_EQ(fs::last_write_time(out / "walk_seed11_opt.pkl"), mtime);
}

TEST(BatchCommandTest, SlurmArrayVariablesPickTheShard) {
  const fs::path dir = test_dir();
  ASSERT_EQ(run_cli({"example", "--out-dir", (dir / "a").string()}).exit_code, 0);
  const CliResult r = run_cli({"batch", "--manifest", (dir / "a/manifest.yaml").string(),
                               "--config", (dir / "a/example.yaml").string(), "--out-dir",
                               (dir / "out").string(), "--set", "num_iters=2"},
                              "SLURM_ARRAY_TASK_ID=2 SLURM_ARRAY_TASK_COUNT=3");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto lines = clip_lines(r);
  ASSERT_EQ(lines.size(), 1u);  // 3 clips, 3 tasks: task 2 takes the last
  EXPECT_EQ(lines.begin()->first, "walk_seed13.pkl");
  EXPECT_TRUE(fs::exists(dir / "out/walk_seed13_opt.pkl"));
  EXPECT_FALSE(fs::exists(dir / "out/walk_seed11_opt.pkl"));
}

}  // namespace
}  // namespace motionopt
