#include "experiments/app/manifest.h"

#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "experiments/app/text_file.h"
#include "experiments/app/usage_error.h"

namespace motionopt {
namespace {

std::string resolve_beside(const std::string& file, const std::string& manifest) {
  namespace fs = std::filesystem;
  if (fs::path(file).is_absolute() || fs::exists(file)) return file;
  const fs::path beside = fs::path(manifest).parent_path() / file;
  return fs::exists(beside) ? beside.string() : file;
}

std::string entry_where(const std::string& path, size_t index, const YAML::Node& node) {
  return path + ":" + std::to_string(node.Mark().line + 1) + ": motions[" +
         std::to_string(index) + "]";
}

std::vector<ManifestEntry> read_list(const YAML::Node& list, const std::string& path) {
  std::vector<ManifestEntry> entries;
  for (size_t i = 0; i < list.size(); ++i) {
    const YAML::Node item = list[i];
    ManifestEntry entry;
    if (item.IsScalar()) {
      entry.file = item.as<std::string>();
    } else if (item.IsMap()) {
      if (!item["file"] || !item["file"].IsScalar())
        throw UsageError(entry_where(path, i, item) + ": expected a 'file' key with a path");
      entry.file = item["file"].as<std::string>();
      if (item["weight"]) {
        try {
          entry.weight = item["weight"].as<double>();
        } catch (const YAML::Exception&) {
          throw UsageError(entry_where(path, i, item) + ".weight: expected a number");
        }
        if (entry.weight < 0)
          throw UsageError(entry_where(path, i, item) + ".weight: expected a value >= 0");
      }
    } else {
      throw UsageError(entry_where(path, i, item) + ": expected a path or {file, weight}");
    }
    entry.file = resolve_beside(entry.file, path);
    entries.push_back(entry);
  }
  return entries;
}

std::vector<ManifestEntry> read_plain_lines(const std::string& text, const std::string& path) {
  std::vector<ManifestEntry> entries;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    line = line.substr(0, line.find('#'));
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos) continue;
    const size_t last = line.find_last_not_of(" \t\r");
    entries.push_back({resolve_beside(line.substr(first, last - first + 1), path), 1.0});
  }
  return entries;
}

int round_half_even(long long numerator, long long denominator) {
  long long quotient = numerator / denominator;
  const long long twice_remainder = 2 * (numerator % denominator);
  if (twice_remainder > denominator || (twice_remainder == denominator && quotient % 2 == 1))
    ++quotient;
  return static_cast<int>(quotient);
}

bool parse_int(const std::string& text, int& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  const long parsed = std::strtol(text.c_str(), &end, 10);
  if (*end != '\0') return false;
  value = static_cast<int>(parsed);
  return true;
}

}  // namespace

std::vector<ManifestEntry> read_manifest(const std::string& path) {
  const std::string text = read_text_file(path, "manifest");
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw UsageError(path + ":" + std::to_string(e.mark.line + 1) + ": bad YAML: " + e.msg);
  }
  std::vector<ManifestEntry> entries;
  if (root.IsMap()) {
    if (!root["motions"] || !root["motions"].IsSequence())
      throw UsageError(path + ": expected a 'motions' list of {file, weight} entries");
    entries = read_list(root["motions"], path);
  } else if (root.IsSequence()) {
    entries = read_list(root, path);
  } else {
    entries = read_plain_lines(text, path);
  }
  if (entries.empty()) throw UsageError(path + ": the manifest lists no motions");
  return entries;
}

ShardRange shard_range(int index, int count, int num_clips) {
  return {round_half_even(static_cast<long long>(index) * num_clips, count),
          round_half_even(static_cast<long long>(index + 1) * num_clips, count)};
}

ShardSpec parse_shard(const std::string& text) {
  const size_t slash = text.find('/');
  ShardSpec spec;
  if (slash == std::string::npos || !parse_int(text.substr(0, slash), spec.index) ||
      !parse_int(text.substr(slash + 1), spec.count) || spec.count < 1 || spec.index < 0 ||
      spec.index >= spec.count)
    throw UsageError("--shard " + text + ": expected I/N with 0 <= I < N, e.g. 0/4");
  return spec;
}

ShardSpec shard_from_environment() {
  const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
  const char* count = std::getenv("SLURM_ARRAY_TASK_COUNT");
  ShardSpec spec;
  if (!id || !count) return spec;
  int min_id = 0;
  if (const char* min = std::getenv("SLURM_ARRAY_TASK_MIN")) parse_int(min, min_id);
  int task = 0, tasks = 0;
  if (!parse_int(id, task) || !parse_int(count, tasks) || tasks < 1 || task - min_id < 0 ||
      task - min_id >= tasks)
    throw UsageError(std::string("SLURM_ARRAY_TASK_ID=") + id + " SLURM_ARRAY_TASK_COUNT=" +
                     count + ": expected 0 <= id - min < count");
  spec.index = task - min_id;
  spec.count = tasks;
  return spec;
}

}  // namespace motionopt
