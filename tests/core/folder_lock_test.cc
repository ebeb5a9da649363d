#include "core/folder_lock.h"

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <optional>

#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

TEST(FolderLock, ASecondWriterIsRefusedUntilTheFirstEnds) {
  testing::TempDir dir;
  const std::string folder = dir.Path("run");
  std::optional<FolderLock> first;
  first.emplace(folder, "ddvnb-train depth");
  EXPECT_TRUE(std::filesystem::is_directory(folder));
  EXPECT_ERROR_MENTIONS(FolderLock(folder, "ddvnb-train depth"), folder, "another ddvnb-train depth",
                        Cat("pid ", ::getpid()));
  first.reset();
  EXPECT_NO_THROW(FolderLock(folder, "ddvnb-train depth"));
}

TEST(FolderLock, AnotherProcessIsRefusedAndTheLockDiesWithItsHolder) {
  testing::TempDir dir;
  const std::string folder = dir.Path("run");
  // Exit status of a child that tries to lock: 0 locked, 3 refused.
  const auto child_locks = [&] {
    const pid_t pid = ::fork();
    if (pid == 0) {
      try {
        FolderLock lock(folder, "test");
        ::_exit(0);
      } catch (const Error&) {
        ::_exit(3);
      }
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  {
    const FolderLock lock(folder, "test");
    EXPECT_EQ(child_locks(), 3);
  }
  EXPECT_EQ(child_locks(), 0);
  // A holder that ended without unlocking (the child's _exit) left the folder free.
  EXPECT_NO_THROW(FolderLock(folder, "test"));
}

}  // namespace
}  // namespace ddvnb
