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

int Entries(const std::string& folder) {
  int n = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(folder)) ++n;
  return n;
}

TEST(AtomicFolder, ASecondOutputReplacesTheFirstWholeAndAFailedOneLeavesItAsItWas) {
  testing::TempDir dir;
  const std::string out = dir.Path("out");
  WriteFolderAtomically(out, "done.txt", [](const std::string& folder) {
    for (const char* name : {"a.png", "b.png", "c.png", "done.txt"}) WriteFileAtomically(folder + "/" + name, name);
  });
  EXPECT_EQ(Entries(out), 4);
  // Fewer files the second time: none of the first run's is left.
  WriteFolderAtomically(out + "/", "done.txt", [](const std::string& folder) {
    WriteFileAtomically(folder + "/a.png", "new");
    WriteFileAtomically(folder + "/done.txt", "");
  });
  EXPECT_EQ(Entries(out), 2);
  EXPECT_EQ(ReadFile(out + "/a.png"), "new");
  // Interrupted: the finished output stays, and no temporary is left beside it.
  EXPECT_THROW(WriteFolderAtomically(out, "done.txt",
                                     [&](const std::string& folder) {
                                       EXPECT_NE(folder, out);
                                       WriteFileAtomically(folder + "/a.png", "half");
                                       throw Error("interrupted");
                                     }),
               Error);
  EXPECT_EQ(ReadFile(out + "/a.png"), "new");
  EXPECT_EQ(Entries(dir.Path()), 1);
  // While it is being written, nothing is at the path.
  WriteFolderAtomically(dir.Path("fresh"), "done.txt", [&](const std::string&) {
    EXPECT_FALSE(std::filesystem::exists(dir.Path("fresh")));
  });
  EXPECT_TRUE(std::filesystem::is_directory(dir.Path("fresh")));
}

TEST(AtomicFolder, AFolderThatIsNotSuchAnOutputIsRefusedNotDeleted) {
  testing::TempDir dir;
  WriteFileAtomically(dir.Path("mine/notes.txt"), "keep");
  const auto write = [](const std::string& folder) { WriteFileAtomically(folder + "/done.txt", ""); };
  EXPECT_ERROR_MENTIONS(WriteFolderAtomically(dir.Path("mine"), "done.txt", write), "mine", "not empty", "done.txt");
  EXPECT_EQ(ReadFile(dir.Path("mine/notes.txt")), "keep");
  EXPECT_ERROR_MENTIONS(WriteFolderAtomically(dir.Path("mine/notes.txt"), "done.txt", write), "not a folder");
  EXPECT_ERROR_MENTIONS(WriteFolderAtomically("/", "done.txt", write), "not an output folder");
  std::filesystem::create_directories(dir.Path("empty"));
  WriteFolderAtomically(dir.Path("empty"), "done.txt", write);  // an empty folder is fine
  EXPECT_TRUE(std::filesystem::exists(dir.Path("empty/done.txt")));
}

}  // namespace
}  // namespace ddvnb
