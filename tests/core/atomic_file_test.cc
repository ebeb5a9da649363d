#include "core/atomic_file.h"

#include <unistd.h>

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
  WriteFolderAtomically(out, "test write", [](const std::string& folder) {
    for (const char* name : {"a.png", "b.png", "sub/c.png"}) WriteFileAtomically(folder + "/" + name, name);
  });
  EXPECT_EQ(Entries(out), 4);  // a.png, b.png, sub/ and the marker
  EXPECT_EQ(ReadFile(out + "/" + kOutputMarker).find("file a.png\nfile b.png\nfile sub/c.png\n") == std::string::npos,
            false);
  // Fewer files the second time: none of the first run's is left.
  WriteFolderAtomically(out + "/", "test write",
                        [](const std::string& folder) { WriteFileAtomically(folder + "/a.png", "new"); });
  EXPECT_EQ(Entries(out), 2);
  EXPECT_EQ(ReadFile(out + "/a.png"), "new");
  // Interrupted: the finished output stays, and no temporary is left beside it.
  EXPECT_THROW(WriteFolderAtomically(out, "test write",
                                     [&](const std::string& folder) {
                                       EXPECT_NE(folder, out);
                                       WriteFileAtomically(folder + "/a.png", "half");
                                       throw Error("interrupted");
                                     }),
               Error);
  EXPECT_EQ(ReadFile(out + "/a.png"), "new");
  EXPECT_EQ(Entries(dir.Path()), 1);
  // While it is being written, nothing is at the path.
  WriteFolderAtomically(dir.Path("fresh"), "test write", [&](const std::string&) {
    EXPECT_FALSE(std::filesystem::exists(dir.Path("fresh")));
  });
  EXPECT_TRUE(std::filesystem::is_directory(dir.Path("fresh")));
}

TEST(AtomicFolder, AFolderThatIsNotSuchAnOutputIsRefusedNotDeleted) {
  testing::TempDir dir;
  WriteFileAtomically(dir.Path("mine/notes.txt"), "keep");
  const auto write = [](const std::string& folder) { WriteFileAtomically(folder + "/poses.txt", ""); };
  EXPECT_ERROR_MENTIONS(WriteFolderAtomically(dir.Path("mine"), "test write", write), "mine", "not empty",
                        kOutputMarker, "never deleted");
  EXPECT_EQ(ReadFile(dir.Path("mine/notes.txt")), "keep");
  EXPECT_ERROR_MENTIONS(WriteFolderAtomically(dir.Path("mine/notes.txt"), "test write", write), "not a folder");
  EXPECT_ERROR_MENTIONS(WriteFolderAtomically("/", "test write", write), "not an output folder");
  std::filesystem::create_directories(dir.Path("empty"));
  WriteFolderAtomically(dir.Path("empty"), "test write", write);  // an empty folder is fine
  EXPECT_TRUE(std::filesystem::exists(dir.Path("empty/poses.txt")));
}

// A user's study folder that holds a file the command also writes (poses.txt) is not its output: before the marker,
// render replaced such a folder whole, video and README with it.
TEST(AtomicFolder, AFolderHoldingAFileTheCommandWritesIsStillNotItsOutput) {
  testing::TempDir dir;
  for (const char* name : {"study/poses.txt", "study/video.mp4", "study/README"}) WriteFileAtomically(dir.Path(name), name);
  const auto write = [](const std::string& folder) { WriteFileAtomically(folder + "/poses.txt", "new"); };
  EXPECT_ERROR_MENTIONS(WriteFolderAtomically(dir.Path("study"), "test write", write), "study", kOutputMarker);
  EXPECT_EQ(ReadFile(dir.Path("study/video.mp4")), "study/video.mp4");
  EXPECT_EQ(ReadFile(dir.Path("study/poses.txt")), "study/poses.txt");
}

TEST(AtomicFolder, AnOutputAUserAddedAFileToOrOfAnotherCommandIsRefused) {
  testing::TempDir dir;
  const auto write = [](const std::string& folder) { WriteFileAtomically(folder + "/000000.png", "depth"); };
  WriteFolderAtomically(dir.Path("out"), "test write", write);
  WriteFileAtomically(dir.Path("out/notes.tex"), "a user's");
  EXPECT_ERROR_MENTIONS(WriteFolderAtomically(dir.Path("out"), "test write", write), "out", "notes.tex",
                        "did not write");
  EXPECT_EQ(ReadFile(dir.Path("out/notes.tex")), "a user's");
  std::filesystem::remove(dir.Path("out/notes.tex"));
  EXPECT_ERROR_MENTIONS(WriteFolderAtomically(dir.Path("out"), "other write", write), "out", "test write",
                        "not of other write");
  WriteFolderAtomically(dir.Path("out"), "test write", write);  // its own command still may
}

TEST(AtomicFolder, ARunRemovesItsOwnStaleTemporariesOnly) {
  testing::TempDir dir;
  // Process ids above the kernel's pid_max (4194304 at most) run no process.
  const std::string gone = "999999999";
  for (const std::string& name : {".out.tmp" + gone, ".out.tmp" + std::to_string(::getppid()), ".other.tmp" + gone})
    WriteFileAtomically(dir.Path(name + "/000000.png"), "half");
  WriteFileAtomically(dir.Path(".traj.tmp" + gone + ".txt"), "half");
  WriteFileAtomically(dir.Path(".traj.tmp" + gone + ".csv"), "half");
  WriteFolderAtomically(dir.Path("out"), "test write", [](const std::string&) {});
  WriteFileAtomically(dir.Path("traj.txt"), "whole");
  EXPECT_FALSE(std::filesystem::exists(dir.Path(".out.tmp" + gone)));
  EXPECT_TRUE(std::filesystem::exists(dir.Path(".out.tmp" + std::to_string(::getppid()))));  // its process runs
  EXPECT_TRUE(std::filesystem::exists(dir.Path(".other.tmp" + gone)));                        // another output's
  EXPECT_FALSE(std::filesystem::exists(dir.Path(".traj.tmp" + gone + ".txt")));
  EXPECT_TRUE(std::filesystem::exists(dir.Path(".traj.tmp" + gone + ".csv")));                 // another file's
}

}  // namespace
}  // namespace ddvnb
