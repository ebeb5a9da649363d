#include "core/input_guard.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "core/atomic_file.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {
namespace fs = std::filesystem;

TEST(InputGuard, AnOutputFileThatIsAnInputUnderAnyNameIsRefused) {
  testing::TempDir dir;
  WriteFileAtomically(dir.Path("seq/poses.txt"), "truth");
  const std::vector<CommandInput> inputs = {{"--gt", dir.Path("seq/poses.txt")}, {"--est", ""}};
  EXPECT_ERROR_MENTIONS(CheckOutputFile("--out", dir.Path("seq/poses.txt"), inputs), "--out", "--gt", "overwrite");
  EXPECT_ERROR_MENTIONS(CheckOutputFile("--out", dir.Path("seq/../seq/./poses.txt"), inputs), "overwrite");
  fs::create_symlink(dir.Path("seq/poses.txt"), dir.Path("link.txt"));
  EXPECT_ERROR_MENTIONS(CheckOutputFile("--out", dir.Path("link.txt"), inputs), "overwrite");
  fs::create_hard_link(dir.Path("seq/poses.txt"), dir.Path("hard.txt"));
  EXPECT_ERROR_MENTIONS(CheckOutputFile("--out", dir.Path("hard.txt"), inputs), "overwrite");
  // A new file beside an input is fine, and so is an input that is not there (nothing to overwrite).
  EXPECT_NO_THROW(CheckOutputFile("--out", dir.Path("seq/metrics.json"), inputs));
  EXPECT_NO_THROW(CheckOutputFile("--out", dir.Path("x.txt"), {{"--timestamps", dir.Path("x.txt")}}));
}

TEST(InputGuard, NothingIsWrittenInsideAFolderTheCommandReads) {
  testing::TempDir dir;
  WriteFileAtomically(dir.Path("gt/000000.png"), "depth");
  const std::vector<CommandInput> inputs = {{"--gt", dir.Path("gt")}};
  EXPECT_ERROR_MENTIONS(CheckOutputFile("--out", dir.Path("gt/metrics.json"), inputs), "--gt", "inside a folder");
  EXPECT_ERROR_MENTIONS(CheckOutputFile("--out", dir.Path("gt/sub/metrics.json"), inputs), "inside a folder");
  EXPECT_ERROR_MENTIONS(CheckOutputFile("--out", dir.Path("gt/"), inputs), "overwrite");
  EXPECT_NO_THROW(CheckOutputFile("--out", dir.Path("gt_metrics.json"), inputs));  // a sibling whose name starts alike
}

TEST(InputGuard, AnOutputFolderReplacedWholeHoldsNoInput) {
  testing::TempDir dir;
  WriteFileAtomically(dir.Path("study/poses.txt"), "poses");
  const std::vector<CommandInput> inputs = {{"--poses", dir.Path("study/poses.txt")}};
  EXPECT_ERROR_MENTIONS(CheckOutputFolder("--out", dir.Path("study"), inputs), "--out", "--poses",
                        "inside the output folder");
  EXPECT_ERROR_MENTIONS(CheckOutputFolder("--out", dir.Path(""), inputs), "inside the output folder");
  EXPECT_NO_THROW(CheckOutputFolder("--out", dir.Path("sequence"), inputs));
  // Writing a file inside it is another matter: the file is new.
  EXPECT_NO_THROW(CheckOutputFile("--out", dir.Path("study/out.txt"), inputs));
}

}  // namespace
}  // namespace ddvnb
