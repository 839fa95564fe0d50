// A batch manifest: the clips to process, in order.
//
// Accepted forms (YAML):
//   motions: [{file: a.pkl, weight: 1.0}, ...]   (PARC / MimicKit dataset files)
//   [a.pkl, b.pkl, ...]                          (a plain list of paths)
//   one path per line in a non-YAML text file ('#' starts a comment)
// A relative path is taken from the working directory when it exists there, else from the
// manifest's folder.
#pragma once

#include <string>
#include <vector>

namespace motionopt {

struct ManifestEntry {
  std::string file;
  double weight = 1.0;
};

// Throws UsageError naming the manifest, the entry index and what was expected.
std::vector<ManifestEntry> read_manifest(const std::string& path);

// Shard `index` of `count`: clips [round(index * n / count), round((index + 1) * n / count)),
// rounding half to even as Python's round() does (MimicKit's split).
struct ShardRange {
  int begin = 0;
  int end = 0;
};
ShardRange shard_range(int index, int count, int num_clips);

// "I/N" -> {I, N}. Throws UsageError unless 0 <= I < N.
struct ShardSpec {
  int index = 0;
  int count = 1;
};
ShardSpec parse_shard(const std::string& text);
// SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT when both are set (task ids are taken
// relative to SLURM_ARRAY_TASK_MIN when that is set), else {0, 1}.
ShardSpec shard_from_environment();

}  // namespace motionopt
