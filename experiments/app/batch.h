// Many clips, one config: the plan (which clip goes where, which shard does what), running
// the clips of one shard in parallel with each failure recorded, and batch_summary.json.
//
// Files in the output folder, per clip NAME (the input's stem + "_opt", made unique):
//   NAME.pkl (or the chosen extension)  the optimized motion
//   NAME.summary.json                   terms before/after, seconds (written by optimize)
//   NAME.failed.json                    {input, error, seconds} of the last failed try
//   NAME.log                            the clip's own log (stderr of its optimize run)
//   .motionopt-locks/NAME.lock          held (flock) by the process running the clip
// A clip is done when its output and its summary both exist. Both are written atomically, one
// after the other; either alone means "not done", so a clip killed between the two is redone.
// batch_summary.json is rebuilt from these files over the WHOLE manifest at the end of every
// shard, under .motionopt-locks/batch_summary.lock, so after the last shard it lists every
// clip whichever shard ran it, however the shards' ends interleave.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/app/manifest.h"

namespace motionopt {

struct ClipTask {
  int index = 0;  // in the manifest
  ManifestEntry entry;
  std::string name;  // NAME above
  std::string output_path, summary_path, failed_path, log_path, lock_path;
};

struct BatchPlan {
  std::string out_dir;
  std::string lock_dir;         // out_dir/.motionopt-locks
  std::vector<ClipTask> all;    // every clip of the manifest
  ShardRange shard;             // this shard's slice of `all`
  ShardSpec spec;
};

// `extension` with its dot (".pkl", ".json").
BatchPlan plan_batch(const std::vector<ManifestEntry>& manifest, const std::string& out_dir,
                     const ShardSpec& shard, const std::string& extension);

// kBusy: another process holds the clip's lock (it is running the clip right now).
enum class ClipStatus { kOptimized, kSkipped, kFailed, kBusy, kPending };
const char* clip_status_name(ClipStatus status);

struct ClipOutcome {
  ClipStatus status = ClipStatus::kPending;
  std::string error;  // one line, for kFailed
  double seconds = 0.0;
};

// Runs one clip: writes task.output_path and task.summary_path, or throws / returns
// kFailed with the error. Called from several threads at once.
using ClipRunner = std::function<ClipOutcome(const ClipTask&)>;

struct BatchProgress {
  int done = 0, failed = 0, skipped = 0, busy = 0, left = 0;
  double elapsed_seconds = 0.0;
  double eta_seconds = -1.0;  // -1 until one clip has run
};

struct BatchRunOptions {
  int jobs = 1;
  bool force = false;  // rerun clips whose output exists
  // Called under a lock after each clip (and once at the start).
  std::function<void(const ClipTask&, const ClipOutcome&, const BatchProgress&)> on_clip;
};

struct BatchResult {
  std::vector<ClipOutcome> outcomes;  // one per clip of the shard, in manifest order
  int optimized = 0, skipped = 0, failed = 0, busy = 0;
  double seconds = 0.0;
};

// Output and summary both exist (the summary is valid JSON).
bool clip_done(const ClipTask& task);

// Runs the shard's clips on `jobs` worker threads. A runner that throws counts as a failed
// clip (the message is kept, NAME.failed.json written); the other clips go on. Each clip runs
// under its lock, after the temporary files a killed run of it left are removed.
BatchResult run_batch(const BatchPlan& plan, const ClipRunner& runner,
                      const BatchRunOptions& options);

// batch_summary.json over the whole manifest, from the files in the output folder.
nlohmann::json collect_batch_summary(const BatchPlan& plan);
// Collects and writes under the plan's summary lock, so concurrent shards never interleave.
void write_batch_summary(const BatchPlan& plan, const std::string& path);

}  // namespace motionopt
