// motionopt batch end to end: 6 clips, one corrupt, run as 3 shards; then a rerun.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <regex>
#include <thread>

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

// Starts the motionopt binary with stdout and stderr into `log`; returns its pid.
pid_t start_cli(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> full = {MOTIONOPT_CLI};
  full.insert(full.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : full) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string log_path = log.string();
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int out = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int in = ::open("/dev/null", O_RDONLY);
    ::dup2(in, STDIN_FILENO);
    ::dup2(out, STDOUT_FILENO);
    ::dup2(out, STDERR_FILENO);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

// "pid (comm) S ppid ...": the state and parent of a process, or state 0 when it is gone.
struct ProcStat {
  char state = 0;
  pid_t ppid = 0;
};
ProcStat proc_stat(pid_t pid) {
  const std::string text = read_all("/proc/" + std::to_string(pid) + "/stat");
  const size_t paren = text.rfind(')');
  ProcStat s;
  if (paren == std::string::npos) return s;
  std::istringstream in(text.substr(paren + 1));
  in >> s.state >> s.ppid;
  return s;
}
bool alive(pid_t pid) {
  const char state = proc_stat(pid).state;
  return state != 0 && state != 'Z';
}
std::vector<pid_t> children_of(pid_t parent) {
  std::vector<pid_t> out;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const pid_t pid = std::stoi(name);
    if (proc_stat(pid).ppid == parent && alive(pid)) out.push_back(pid);
  }
  return out;
}
// Polls `done` every 50 ms for up to `seconds` (a bound, not a timing assert).
template <typename Predicate>
bool wait_for(Predicate done, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return true;
}
std::vector<std::string> files_named_like(const fs::path& dir, const std::string& part) {
  std::vector<std::string> out;
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    if (entry.path().filename().string().find(part) != std::string::npos)
      out.push_back(entry.path().filename().string());
  return out;
}

// kill -9 of the batch in the middle of a clip: its optimize run dies with it, nothing of
// the clip is written, and a rerun completes the batch without redoing the clip done before.
TEST(BatchCommandTest, KillNineMidClipLeavesNoOutputAndARerunCompletes) {
  const fs::path dir = test_dir();
  ASSERT_EQ(run_cli({"example", "--out-dir", (dir / "a").string()}).exit_code, 0);
  const fs::path out = dir / "out";
  auto args = [&](const std::string& iters, std::vector<std::string> extra) {
    std::vector<std::string> a = {"batch", "--manifest", (dir / "a/manifest.yaml").string(),
                                  "--config", (dir / "a/example.yaml").string(), "--out-dir",
                                  out.string(), "--set", "num_iters=" + iters};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  ASSERT_EQ(run_cli(args("3", {"--shard", "0/3"})).exit_code, 0);  // walk_seed11 done
  const auto first_done = fs::last_write_time(out / "walk_seed11_opt.pkl");

  // Far more iterations than the test waits for: the kill always lands mid-clip.
  const pid_t batch = start_cli(args("100000000", {}), dir / "killed_batch.log");
  ASSERT_GT(batch, 0);
  pid_t clip_run = 0;
  const auto optimize_running = [&] {
    for (pid_t child : children_of(batch))  // after its exec, not between fork and exec
      if (read_all("/proc/" + std::to_string(child) + "/cmdline").find("optimize") !=
          std::string::npos)
        clip_run = child;
    return clip_run != 0;
  };
  ASSERT_TRUE(wait_for(optimize_running, 60)) << read_all(dir / "killed_batch.log");
  ASSERT_EQ(::kill(batch, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(batch, &status, 0), batch);
  EXPECT_TRUE(WIFSIGNALED(status));
  EXPECT_TRUE(wait_for([&] { return !alive(clip_run); }, 30))
      << "the optimize run outlived its batch";

  EXPECT_FALSE(fs::exists(out / "walk_seed12_opt.pkl"));
  EXPECT_FALSE(fs::exists(out / "walk_seed12_opt.summary.json"));
  EXPECT_FALSE(fs::exists(out / "walk_seed13_opt.pkl"));
  EXPECT_TRUE(files_named_like(out, ".tmp-").empty());
  // What a kill in the middle of a write would leave: the writer's temporary file.
  std::ofstream(out / ".walk_seed12_opt.pkl.tmp-Qw12Er") << "\x80\x04 half a pickle";

  const CliResult rerun = run_cli(args("3", {}));
  EXPECT_EQ(rerun.exit_code, 0) << rerun.err;
  const auto lines = clip_lines(rerun);
  EXPECT_EQ(lines.at("walk_seed11.pkl"), "skipped;");
  EXPECT_EQ(lines.at("walk_seed12.pkl"), "optimized;");
  EXPECT_EQ(lines.at("walk_seed13.pkl"), "optimized;");
  EXPECT_EQ(fs::last_write_time(out / "walk_seed11_opt.pkl"), first_done);
  EXPECT_TRUE(files_named_like(out, ".tmp-").empty());
  const nlohmann::json summary = read_json(out / "batch_summary.json");
  EXPECT_EQ(summary["done"], 3);
  EXPECT_TRUE(summary["all_succeeded"].get<bool>());
  // The output of the clip that was killed is whole: it evaluates.
  EXPECT_EQ(run_cli({"eval", "--char", (dir / "a/humanoid_example.xml").string(), "--motion",
                     (out / "walk_seed12_opt.pkl").string()})
                .exit_code,
            0);
}

// On a mesh terrain the vdb grid is built once per batch and read from the cache after.
TEST(BatchCommandTest, ClipsOfABatchShareOneGridThroughTheCache) {
  const fs::path dir = test_dir();
  ASSERT_EQ(run_cli({"example", "--out-dir", (dir / "a").string()}).exit_code, 0);
  std::ofstream(dir / "two.yaml") << "- " << (dir / "a/clips/walk_seed11.pkl").string() << "\n- "
                                  << (dir / "a/clips/walk_seed12.pkl").string() << "\n";
  auto batch = [&](const std::string& out, std::vector<std::string> extra) {
    std::vector<std::string> args = {"batch", "--manifest", (dir / "two.yaml").string(),
                                     "--config", (dir / "a/example_overhang.yaml").string(),
                                     "--out-dir", (dir / out).string(), "--set", "num_iters=2"};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_cli(args);
  };
  const CliResult cached = batch("cached", {});
  ASSERT_EQ(cached.exit_code, 0) << cached.err;
  const auto grids = files_named_like(dir / "cached/.motionopt-grids", ".vdb");
  EXPECT_EQ(grids.size(), 1u);
  const nlohmann::json summary = read_json(dir / "cached/batch_summary.json");
  ASSERT_EQ(summary["done"], 2);
  for (const auto& clip : summary["clips"])
    EXPECT_TRUE(clip["timings"].contains("terrain_and_sdf"));

  const CliResult uncached = batch("uncached", {"--no-grid-cache"});
  ASSERT_EQ(uncached.exit_code, 0) << uncached.err;
  EXPECT_FALSE(fs::exists(dir / "uncached/.motionopt-grids"));
  // The cached grid is the grid: the same result either way.
  EXPECT_EQ(read_all(dir / "cached/walk_seed12_opt.pkl"),
            read_all(dir / "uncached/walk_seed12_opt.pkl"));
}

}  // namespace
}  // namespace motionopt
