#include "experiments/app/manifest.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>

#include "experiments/app/usage_error.h"

namespace motionopt {
namespace {
namespace fs = std::filesystem;

std::string write_temp(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / "motionopt_manifest_test";
  fs::create_directories(dir);
  const fs::path path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

TEST(ManifestTest, ReadsParcAndMimicKitForm) {
  const auto m = read_manifest(
      write_temp("m1.yaml", "motions:\n  - file: /data/a.pkl\n    weight: 2.5\n  - {file: b.pkl}\n"));
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].file, "/data/a.pkl");
  EXPECT_DOUBLE_EQ(m[0].weight, 2.5);
  EXPECT_DOUBLE_EQ(m[1].weight, 1.0);
}

TEST(ManifestTest, RelativePathsResolveBesideTheManifestWhenTheyExistThere) {
  write_temp("beside.pkl", "x");
  const auto m = read_manifest(write_temp("m2.yaml", "- beside.pkl\n- not_there.pkl\n"));
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(fs::path(m[0].file).filename(), "beside.pkl");
  EXPECT_TRUE(fs::exists(m[0].file));
  EXPECT_EQ(m[1].file, "not_there.pkl");
}

TEST(ManifestTest, ReadsPlainLines) {
  const auto m = read_manifest(write_temp("m3.txt", "# clips\n/x/a.pkl\n\n/x/b.pkl  # second\n"));
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[1].file, "/x/b.pkl");
}

TEST(ManifestTest, BadEntriesAreUsageErrors) {
  EXPECT_THROW(read_manifest(write_temp("bad1.yaml", "motions:\n  - weight: 1\n")), UsageError);
  EXPECT_THROW(read_manifest(write_temp("bad2.yaml", "motions:\n  - {file: a, weight: x}\n")),
               UsageError);
  EXPECT_THROW(read_manifest(write_temp("bad3.yaml", "motions: 3\n")), UsageError);
  EXPECT_THROW(read_manifest(write_temp("bad4.yaml", "[]\n")), UsageError);
  EXPECT_THROW(read_manifest("/nonexistent.yaml"), UsageError);
}

// Python: [round(i * n / w) for i in range(w + 1)]
TEST(ManifestTest, ShardsFollowPythonRounding) {
  // n = 6, w = 4: boundaries 0, 1.5->2, 3, 4.5->4, 6
  EXPECT_EQ(shard_range(0, 4, 6).end, 2);
  EXPECT_EQ(shard_range(1, 4, 6).end, 3);
  EXPECT_EQ(shard_range(2, 4, 6).end, 4);
  EXPECT_EQ(shard_range(3, 4, 6).end, 6);
  // n = 10, w = 4: 0, 2.5->2, 5, 7.5->8, 10
  EXPECT_EQ(shard_range(1, 4, 10).begin, 2);
  EXPECT_EQ(shard_range(3, 4, 10).begin, 8);
}

TEST(ManifestTest, ShardsCoverEveryClipOnce) {
  for (int n : {0, 1, 5, 6, 17}) {
    for (int w : {1, 2, 3, 7}) {
      int expected_begin = 0;
      for (int i = 0; i < w; ++i) {
        const ShardRange r = shard_range(i, w, n);
        EXPECT_EQ(r.begin, expected_begin);
        EXPECT_LE(r.begin, r.end);
        expected_begin = r.end;
      }
      EXPECT_EQ(expected_begin, n);
    }
  }
}

TEST(ManifestTest, ParsesShardSpecs) {
  EXPECT_EQ(parse_shard("2/3").index, 2);
  EXPECT_EQ(parse_shard("2/3").count, 3);
  for (const char* bad : {"3/3", "-1/2", "1", "a/b", "1/0", "1/2x"})
    EXPECT_THROW(parse_shard(bad), UsageError) << bad;
}

TEST(ManifestTest, ShardFromSlurmEnvironment) {
  unsetenv("SLURM_ARRAY_TASK_ID");
  unsetenv("SLURM_ARRAY_TASK_COUNT");
  unsetenv("SLURM_ARRAY_TASK_MIN");
  EXPECT_EQ(shard_from_environment().count, 1);
  setenv("SLURM_ARRAY_TASK_ID", "3", 1);
  setenv("SLURM_ARRAY_TASK_COUNT", "4", 1);
  setenv("SLURM_ARRAY_TASK_MIN", "1", 1);
  EXPECT_EQ(shard_from_environment().index, 2);
  EXPECT_EQ(shard_from_environment().count, 4);
  setenv("SLURM_ARRAY_TASK_ID", "9", 1);
  EXPECT_THROW(shard_from_environment(), UsageError);
  unsetenv("SLURM_ARRAY_TASK_ID");
  unsetenv("SLURM_ARRAY_TASK_COUNT");
  unsetenv("SLURM_ARRAY_TASK_MIN");
}

}  // namespace
}  // namespace motionopt
