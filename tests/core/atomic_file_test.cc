#include "core/atomic_file.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

TEST(AtomicFile, FailedWriteKeepsTheOldFileAndNoTemporary) {
  testing::TempDir dir;
  const std::string path = dir.Path("out.txt");
  WriteFileAtomically(path, "complete");
  EXPECT_THROW(WriteAtomically(path,
                               [](const std::string& temporary) {
                                 WriteFileAtomically(temporary, "half");
                                 throw Error("interrupted");
                               }),
               Error);
  EXPECT_EQ(ReadFile(path), "complete");
  int files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir.Path())) ++files;
  EXPECT_EQ(files, 1);
}

TEST(AtomicFile, TemporaryKeepsTheExtension) {
  testing::TempDir dir;
  std::string seen;
  WriteAtomically(dir.Path("x.png"), [&](const std::string& temporary) {
    seen = temporary;
    WriteFileAtomically(temporary, "");
  });
  EXPECT_EQ(std::filesystem::path(seen).extension(), ".png");
  EXPECT_NE(seen, dir.Path("x.png"));
  EXPECT_TRUE(std::filesystem::exists(dir.Path("x.png")));
}

}  // namespace
}  // namespace ddvnb
