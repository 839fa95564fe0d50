#include "experiments/app/batch.h"

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include "io/atomic_file.h"
#include "io/file_lock.h"

namespace motionopt {
namespace fs = std::filesystem;

namespace {

std::string stem_of(const std::string& path) {
  std::string stem = fs::path(path).stem().string();
  return stem.empty() ? "clip" : stem;
}

nlohmann::json read_json_or_null(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return nullptr;
  try {
    std::ifstream in(path);
    return nlohmann::json::parse(in);
  } catch (const std::exception&) {
    return nullptr;  // half-written or foreign: treat as absent
  }
}

}  // namespace

const char* clip_status_name(ClipStatus status) {
  switch (status) {
    case ClipStatus::kOptimized: return "optimized";
    case ClipStatus::kSkipped: return "skipped";
    case ClipStatus::kFailed: return "failed";
    case ClipStatus::kBusy: return "busy (running in another process)";
    case ClipStatus::kPending: return "pending";
  }
  return "?";
}

BatchPlan plan_batch(const std::vector<ManifestEntry>& manifest, const std::string& out_dir,
                     const ShardSpec& shard, const std::string& extension) {
  BatchPlan plan;
  plan.out_dir = out_dir;
  plan.lock_dir = (fs::path(out_dir) / ".motionopt-locks").string();
  plan.spec = shard;
  plan.shard = shard_range(shard.index, shard.count, static_cast<int>(manifest.size()));
  // Names come from the whole manifest so that every shard agrees on them.
  std::map<std::string, int> stem_count;
  for (const ManifestEntry& e : manifest) ++stem_count[stem_of(e.file)];
  for (size_t i = 0; i < manifest.size(); ++i) {
    ClipTask task;
    task.index = static_cast<int>(i);
    task.entry = manifest[i];
    const std::string stem = stem_of(manifest[i].file);
    task.name = stem_count[stem] > 1 ? stem + "_" + std::to_string(i) + "_opt" : stem + "_opt";
    const fs::path base = fs::path(out_dir) / task.name;
    task.output_path = base.string() + extension;
    task.summary_path = base.string() + ".summary.json";
    task.failed_path = base.string() + ".failed.json";
    task.log_path = base.string() + ".log";
    task.lock_path = (fs::path(plan.lock_dir) / (task.name + ".lock")).string();
    plan.all.push_back(task);
  }
  return plan;
}

bool clip_done(const ClipTask& task) {
  std::error_code ec;
  return fs::exists(task.output_path, ec) && read_json_or_null(task.summary_path).is_object();
}

BatchResult run_batch(const BatchPlan& plan, const ClipRunner& runner,
                      const BatchRunOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const int first = plan.shard.begin;
  const int count = plan.shard.end - plan.shard.begin;
  BatchResult result;
  result.outcomes.resize(count);
  fs::create_directories(plan.lock_dir);

  std::mutex mutex;
  BatchProgress progress;
  progress.left = count;
  double run_seconds = 0.0;  // summed over clips that ran, for the ETA
  int ran = 0;
  std::atomic<int> next{0};
  const int jobs = std::max(1, std::min(options.jobs, std::max(count, 1)));

  auto report = [&](int k, const ClipOutcome& outcome) {
    std::lock_guard<std::mutex> lock(mutex);
    result.outcomes[k] = outcome;
    --progress.left;
    switch (outcome.status) {
      case ClipStatus::kOptimized: ++progress.done; break;
      case ClipStatus::kSkipped: ++progress.skipped; break;
      case ClipStatus::kFailed: ++progress.failed; break;
      case ClipStatus::kBusy: ++progress.busy; break;
      case ClipStatus::kPending: break;
    }
    if (outcome.status == ClipStatus::kOptimized || outcome.status == ClipStatus::kFailed) {
      run_seconds += outcome.seconds;
      ++ran;
    }
    progress.elapsed_seconds = std::chrono::duration<double>(Clock::now() - start).count();
    progress.eta_seconds = ran > 0 ? run_seconds / ran * progress.left / jobs : -1.0;
    if (options.on_clip) options.on_clip(plan.all[first + k], outcome, progress);
  };

  // The clip's whole life under its lock; returns kSkipped/kBusy without running it.
  auto run_clip = [&](const ClipTask& task) -> ClipOutcome {
    ClipOutcome outcome;
    if (!options.force && clip_done(task)) return {ClipStatus::kSkipped, "", 0.0};
    std::optional<FileLock> lock = FileLock::try_lock(task.lock_path);
    if (!lock) return {ClipStatus::kBusy, "", 0.0};
    // Another process may have finished it between the check and the lock.
    if (!options.force && clip_done(task)) return {ClipStatus::kSkipped, "", 0.0};
    for (const std::string* path : {&task.output_path, &task.summary_path, &task.failed_path})
      remove_stale_temporaries(*path);
    const auto clip_start = Clock::now();
    try {
      outcome = runner(task);
    } catch (const std::exception& e) {
      outcome.status = ClipStatus::kFailed;
      outcome.error = e.what();
    }
    outcome.seconds = std::chrono::duration<double>(Clock::now() - clip_start).count();
    std::error_code ec;
    if (outcome.status == ClipStatus::kOptimized && !clip_done(task)) {
      outcome.status = ClipStatus::kFailed;
      outcome.error = "finished without writing " +
                      (fs::exists(task.output_path, ec) ? task.summary_path : task.output_path);
    }
    if (outcome.status == ClipStatus::kFailed) {
      nlohmann::json failed = {{"input", task.entry.file},
                               {"error", outcome.error},
                               {"seconds", outcome.seconds}};
      write_file_atomically(task.failed_path, failed.dump(2) + "\n");
    } else {
      fs::remove(task.failed_path, ec);
    }
    return outcome;
  };

  auto worker = [&]() {
    for (int k = next++; k < count; k = next++) {
      ClipOutcome outcome;
      try {
        outcome = run_clip(plan.all[first + k]);
      } catch (const std::exception& e) {  // the lock or failed.json could not be written
        outcome = {ClipStatus::kFailed, e.what(), 0.0};
      }
      report(k, outcome);
    }
  };

  std::vector<std::thread> threads;
  for (int j = 1; j < jobs; ++j) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();

  result.optimized = progress.done;
  result.skipped = progress.skipped;
  result.failed = progress.failed;
  result.busy = progress.busy;
  result.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

nlohmann::json collect_batch_summary(const BatchPlan& plan) {
  nlohmann::json clips = nlohmann::json::array();
  int done = 0, failed = 0, pending = 0;
  for (const ClipTask& task : plan.all) {
    nlohmann::json clip = {{"index", task.index},
                           {"input", task.entry.file},
                           {"weight", task.entry.weight},
                           {"output", task.output_path}};
    const nlohmann::json summary = read_json_or_null(task.summary_path);
    const nlohmann::json failure = read_json_or_null(task.failed_path);
    if (clip_done(task)) {
      clip["status"] = "done";
      ++done;
      for (const char* key :
           {"before", "after", "iterations", "seconds", "seconds_per_iter", "timings"})
        if (summary.contains(key)) clip[key] = summary[key];
    } else if (!failure.is_null()) {
      clip["status"] = "failed";
      clip["error"] = failure.value("error", std::string());
      clip["seconds"] = failure.value("seconds", 0.0);
      ++failed;
    } else {
      clip["status"] = "pending";
      ++pending;
    }
    clips.push_back(clip);
  }
  return {{"clips", clips},
          {"num_clips", plan.all.size()},
          {"done", done},
          {"failed", failed},
          {"pending", pending},
          {"all_succeeded", done == static_cast<int>(plan.all.size())}};
}

void write_batch_summary(const BatchPlan& plan, const std::string& path) {
  fs::create_directories(plan.lock_dir);
  // Collecting under the lock too: a shard that ends second sees the first one's clips.
  const FileLock lock((fs::path(plan.lock_dir) / "batch_summary.lock").string());
  remove_stale_temporaries(path);
  write_file_atomically(path, collect_batch_summary(plan).dump(2) + "\n");
}

}  // namespace motionopt
