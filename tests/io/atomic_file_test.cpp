#include "io/atomic_file.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "tests/io/io_test_util.h"

namespace motionopt {
namespace {

namespace fs = std::filesystem;

size_t files_in(const fs::path& dir) {
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.is_regular_file() ? 1 : 0;
  return n;
}

TEST(AtomicFile, WritesAndReplacesWithoutLeavingTemporaries) {
  test::ScratchDir dir;
  const std::string path = dir.file("out.txt");
  write_file_atomically(path, "first");
  EXPECT_EQ(test::read_text(path), "first");
  write_file_atomically(path, "second, longer");
  EXPECT_EQ(test::read_text(path), "second, longer");
  EXPECT_EQ(files_in(dir.path()), 1u);
  EXPECT_EQ(fs::status(path).permissions() & fs::perms::owner_read, fs::perms::owner_read);
}

TEST(AtomicFile, UncommittedWriterLeavesTargetUntouched) {
  test::ScratchDir dir;
  const std::string path = dir.file("out.txt");
  write_file_atomically(path, "old");
  {
    AtomicFileWriter writer(path);
    writer.stream() << "half written";
    EXPECT_TRUE(fs::exists(writer.temp_path()));
    EXPECT_EQ(fs::path(writer.temp_path()).parent_path(), dir.path());
  }
  EXPECT_EQ(test::read_text(path), "old");
  EXPECT_EQ(files_in(dir.path()), 1u);
}

TEST(AtomicFile, StaleTemporariesOfAKilledWriterAreRemovedOthersKept) {
  test::ScratchDir dir;
  const std::string path = dir.file("out.pkl");
  write_file_atomically(path, "done");
  // What a writer killed before commit() leaves: its mkstemp file, never renamed.
  std::string stale;
  {
    AtomicFileWriter writer(path);
    writer.stream() << "half";
    stale = writer.temp_path();
    fs::copy_file(stale, stale + "-copy");
  }
  fs::rename(stale + "-copy", stale);
  write_file_atomically(dir.file("other.pkl"), "x");
  std::ofstream(dir.file(".out.pkl.tmp-notsixchars")) << "not mkstemp's";
  std::ofstream(dir.file(".out.pkl.summary.tmp-ABCDEF")) << "another target's";
  EXPECT_EQ(files_in(dir.path()), 5u);
  EXPECT_EQ(remove_stale_temporaries(path), 1);
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_EQ(test::read_text(path), "done");
  EXPECT_EQ(files_in(dir.path()), 4u);
  EXPECT_EQ(remove_stale_temporaries(path), 0);
  EXPECT_EQ(remove_stale_temporaries(dir.file("missing/out.pkl")), 0);
}

TEST(AtomicFile, MissingFolderIsAnErrorNamingThePath) {
  test::ScratchDir dir;
  const std::string path = dir.file("no/such/folder/out.txt");
  try {
    write_file_atomically(path, "x");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(AtomicFile, SameFileSeesThroughDotsAndSymlinks) {
  test::ScratchDir dir;
  const std::string a = dir.file("a.pkl");
  write_file_atomically(a, "x");
  fs::create_symlink(a, dir.file("link.pkl"));
  EXPECT_TRUE(same_file(a, dir.path().string() + "/./a.pkl"));
  EXPECT_TRUE(same_file(a, dir.file("link.pkl")));
  EXPECT_FALSE(same_file(a, dir.file("b.pkl")));
  EXPECT_TRUE(same_file(dir.file("new.pkl"), dir.path().string() + "/sub/../new.pkl"));
}

TEST(AtomicFile, RefusesOverwritingAnInputUnlessForced) {
  test::ScratchDir dir;
  const std::string in = dir.file("in.pkl");
  write_file_atomically(in, "x");
  try {
    refuse_overwriting_input(in, {dir.file("other.pkl"), in}, false);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("same file as input"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(refuse_overwriting_input(in, {in}, true));
  EXPECT_NO_THROW(refuse_overwriting_input(dir.file("out.pkl"), {in}, false));
}

}  // namespace
}  // namespace motionopt
