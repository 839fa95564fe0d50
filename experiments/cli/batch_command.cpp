// motionopt batch --manifest M.yaml --config CFG --out-dir DIR [--jobs K] [--shard I/N]
//                 [--force] [--no-grid-cache] [--set k=v]
// Each clip runs as its own `motionopt optimize` process, so a clip that crashes is recorded
// as failed and the others go on. Exit code 0 when no clip of the shard failed, else 1.
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <thread>

#include "experiments/app/batch.h"
#include "experiments/app/usage_error.h"
#include "experiments/cli/commands.h"
#include "experiments/cli/config_request.h"

extern char** environ;

namespace motionopt {
namespace {

std::string self_executable() {
  char buffer[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buffer, sizeof(buffer) - 1);
  if (n <= 0) throw std::runtime_error("batch: cannot find the motionopt executable");
  return std::string(buffer, n);
}

std::string last_line_of(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  return last;
}

// Runs argv with stdout and stderr into log_path; returns the exit status (128 + signal).
// The child is killed when the thread that started it dies (kill -9 of the batch, scancel),
// so no orphaned optimize run goes on writing into the output folder behind a rerun.
int run_process(const std::vector<std::string>& args, const std::string& log_path) {
  // Everything the child needs is prepared here: between fork and exec only system calls.
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("batch: cannot start " + args[0] + ": fork failed");
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the batch died before prctl
    const int log = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    const int null = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
    if (log < 0 || null < 0) ::_exit(126);
    ::dup2(null, STDIN_FILENO);
    ::dup2(log, STDOUT_FILENO);
    ::dup2(log, STDERR_FILENO);
    ::execve(argv[0], argv.data(), environ);
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) >= 126 && last_line_of(log_path).empty())
    throw std::runtime_error("batch: cannot start " + args[0] + " (log " + log_path + ")");
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 1;
}

std::string format_duration(double seconds) {
  if (seconds < 0) return "--:--";
  const int s = static_cast<int>(seconds + 0.5);
  std::ostringstream out;
  out << s / 60 << ":" << std::setw(2) << std::setfill('0') << s % 60;
  return out.str();
}

}  // namespace

void add_batch_command(CLI::App& app) {
  struct Flags {
    ConfigOptions config;
    std::string manifest, out_dir, shard, extension = ".pkl";
    int jobs = 1;
    bool force = false;
    bool no_grid_cache = false;
  };
  auto flags = std::make_shared<Flags>();
  CLI::App* command = app.add_subcommand(
      "batch",
      "Optimize every clip of a manifest (PARC/MimicKit motions: [{file, weight}] or a list of "
      "paths), in parallel, resumable, shardable; writes batch_summary.json");
  command->add_option("--manifest", flags->manifest, "Manifest YAML; else motions_yaml_path")
      ->check(CLI::ExistingFile);
  add_config_options(*command, flags->config, /*required=*/true);
  command->add_option("--out-dir,-o", flags->out_dir, "Output folder; else output_folder_path");
  command->add_option("--jobs,-j", flags->jobs, "Clips run at once")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command->add_option("--shard", flags->shard,
                      "I/N: run only the I-th of N contiguous slices (MimicKit's split); default "
                      "from SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT");
  command->add_option("--ext", flags->extension, "Output extension (.pkl or .json)")
      ->check(CLI::IsMember({".pkl", ".json"}))
      ->capture_default_str();
  command->add_flag("--force", flags->force, "Rerun clips whose output exists");
  command->add_flag("--no-grid-cache", flags->no_grid_cache,
                    "Without terrain.cache_dir, the vdb backend's grids are cached in "
                    "OUT_DIR/.motionopt-grids for the batch's clips; this builds them in every "
                    "clip instead");
  command->callback([flags]() {
    // Load once here so a bad config fails the batch up front, not every clip.
    const Config config = load_config_with_overrides(flags->config);
    if (flags->manifest.empty() && !config.motions_yaml_path.empty())
      flags->manifest = resolve_input_path(config.motions_yaml_path, config);
    if (flags->manifest.empty())
      throw UsageError("batch: no manifest (use --manifest or the config key motions_yaml_path)");
    if (flags->out_dir.empty()) flags->out_dir = config.output_folder_path;
    if (flags->out_dir.empty())
      throw UsageError("batch: no output folder (use --out-dir or the config key output_folder_path)");
    const ShardSpec shard =
        flags->shard.empty() ? shard_from_environment() : parse_shard(flags->shard);
    const BatchPlan plan =
        plan_batch(read_manifest(flags->manifest), flags->out_dir, shard, flags->extension);
    const std::string exe = self_executable();
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    const int threads_per_clip =
        config.threads > 0 ? config.threads
                           : std::max(1, static_cast<int>(cores) / std::max(1, flags->jobs));

    // Clips of one batch usually share a terrain: its vdb grid (the only backend with a cache)
    // is built by the first clips and read from the cache by the others (terrain loading per
    // 254-frame clip on the example's mesh 1.5-2.1 s -> 0.15-0.23 s, against ~30 s of 1000
    // iterations; experiments/scripts/batch_throughput.sh).
    std::vector<std::string> extra_overrides = {"threads=" + std::to_string(threads_per_clip)};
    if (config.terrain.cache_dir.empty() && !flags->no_grid_cache)
      extra_overrides.push_back(
          "terrain.cache_dir=" +
          (std::filesystem::absolute(flags->out_dir) / ".motionopt-grids").string());

    const ClipRunner runner = [&](const ClipTask& task) {
      std::vector<std::string> args = {exe, "optimize", "--quiet", "--config",
                                       flags->config.config_path, "--motion", task.entry.file,
                                       "--out", task.output_path, "--summary", task.summary_path};
      for (const std::string& s : flags->config.overrides) args.insert(args.end(), {"--set", s});
      for (const std::string& s : extra_overrides) args.insert(args.end(), {"--set", s});
      const int status = run_process(args, task.log_path);
      ClipOutcome outcome;
      outcome.status = status == 0 ? ClipStatus::kOptimized : ClipStatus::kFailed;
      if (status != 0) {
        outcome.error = last_line_of(task.log_path);
        if (outcome.error.empty())
          outcome.error = "optimize exited with status " + std::to_string(status);
      }
      return outcome;
    };

    const bool terminal = ::isatty(STDERR_FILENO);
    const int count = plan.shard.end - plan.shard.begin;
    std::cerr << "motionopt batch: shard " << shard.index << "/" << shard.count << ": clips "
              << plan.shard.begin << ".." << plan.shard.end << " of " << plan.all.size() << ", "
              << flags->jobs << " at once, " << threads_per_clip << " thread(s) each\n";
    BatchRunOptions options;
    options.jobs = flags->jobs;
    options.force = flags->force;
    options.on_clip = [&](const ClipTask& task, const ClipOutcome& outcome,
                          const BatchProgress& progress) {
      if (terminal) std::cerr << "\r\033[K";
      std::cerr << "[" << (count - progress.left) << "/" << count << "] " << task.entry.file
                << ": " << clip_status_name(outcome.status);
      if (outcome.status == ClipStatus::kOptimized)
        std::cerr << " in " << std::fixed << std::setprecision(1) << outcome.seconds << " s";
      if (outcome.status == ClipStatus::kFailed) std::cerr << ": " << outcome.error;
      std::cerr << "\n";
      if (terminal)
        std::cerr << "done " << progress.done + progress.skipped << ", failed " << progress.failed
                  << ", left " << progress.left << ", ETA "
                  << format_duration(progress.eta_seconds) << std::flush;
    };
    const BatchResult result = run_batch(plan, runner, options);
    if (terminal) std::cerr << "\r\033[K";
    const std::string summary_path = flags->out_dir + "/batch_summary.json";
    write_batch_summary(plan, summary_path);
    std::cerr << "motionopt batch: " << result.optimized << " optimized, " << result.skipped
              << " skipped (done before), " << result.failed << " failed, " << result.busy
              << " busy (running in another process) in " << std::fixed << std::setprecision(1)
              << result.seconds << " s; summary: " << summary_path << "\n";
    if (result.failed > 0) throw ExitStatus(kFailureExitCode);
  });
}

}  // namespace motionopt
