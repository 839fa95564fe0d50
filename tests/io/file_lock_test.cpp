#include "io/file_lock.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>

#include "tests/io/io_test_util.h"

namespace motionopt {
namespace {

namespace fs = std::filesystem;

TEST(FileLock, HeldLockIsBusyUntilReleased) {
  test::ScratchDir dir;
  const std::string path = dir.file("a.lock");
  {
    const FileLock held(path);
    EXPECT_TRUE(fs::exists(path));
    // A second open file description conflicts even inside one process (flock semantics).
    EXPECT_FALSE(FileLock::try_lock(path).has_value());
  }
  std::optional<FileLock> again = FileLock::try_lock(path);
  EXPECT_TRUE(again.has_value());
  EXPECT_TRUE(fs::exists(path));  // the file stays for the next holder
}

TEST(FileLock, KilledHolderReleasesIt) {
  test::ScratchDir dir;
  const std::string path = dir.file("a.lock");
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const FileLock held(path);
    const char byte = 1;
    if (::write(ready[1], &byte, 1) != 1) ::_exit(1);
    ::pause();
    ::_exit(0);
  }
  char byte = 0;
  ASSERT_EQ(::read(ready[0], &byte, 1), 1);
  EXPECT_FALSE(FileLock::try_lock(path).has_value());
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_TRUE(FileLock::try_lock(path).has_value());
  ::close(ready[0]);
  ::close(ready[1]);
}

TEST(FileLock, MissingFolderIsAnErrorNamingTheFile) {
  test::ScratchDir dir;
  const std::string path = dir.file("no/such/folder/a.lock");
  try {
    const FileLock lock(path);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace motionopt
