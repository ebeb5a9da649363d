#include "infer/track_job.h"

#include <filesystem>
#include <limits>

#include <gtest/gtest.h>

#include "core/atomic_file.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

TEST(FrameTimestamps, FromTheFrameRateTheFileGivenOrTheOneBesideTheFrames) {
  testing::TempDir dir;
  EXPECT_EQ(FrameTimestamps(3, "", dir.Path("video.avi"), 20), (std::vector<double>{0, 0.05, 0.1}));
  WriteFileAtomically(dir.Path("stamps.txt"), "# t (s)\n0.5\n\n0.75 \n1.0\r\n");
  EXPECT_EQ(FrameTimestamps(3, dir.Path("stamps.txt"), dir.Path("video.avi"), 20),
            (std::vector<double>{0.5, 0.75, 1.0}));
  std::filesystem::create_directories(dir.Path("seq/rgb"));
  WriteFileAtomically(dir.Path("seq/timestamps.txt"), "2\n3\n");
  EXPECT_EQ(FrameTimestamps(2, "", dir.Path("seq/rgb"), 20), (std::vector<double>{2, 3}));
  EXPECT_ERROR_MENTIONS(FrameTimestamps(3, "", dir.Path("seq/rgb"), 20), "timestamps.txt", "2 timestamps for 3 frames");
  EXPECT_ERROR_MENTIONS(FrameTimestamps(3, "", dir.Path("video.avi"), 0), "--fps");
  // An infinite rate gave every frame the time 0.
  EXPECT_ERROR_MENTIONS(FrameTimestamps(3, "", dir.Path("video.avi"), std::numeric_limits<double>::infinity()),
                        "--fps", "finite");
}

TEST(FrameTimestamps, AStampThatIsNotANumberNotFiniteOrNotAfterTheLastNamesItsLine) {
  testing::TempDir dir;
  const auto stamps_of = [&](const std::string& text) {
    WriteFileAtomically(dir.Path("t.txt"), text);
    return FrameTimestamps(3, dir.Path("t.txt"), dir.Path("v.avi"), 30);
  };
  EXPECT_ERROR_MENTIONS(stamps_of("0\nx\n2\n"), "t.txt:2", "not a timestamp");
  EXPECT_ERROR_MENTIONS(stamps_of("0\n1.5s\n2\n"), "t.txt:2", "not a timestamp");  // was read as 1.5
  EXPECT_ERROR_MENTIONS(stamps_of("0\nnan\n2\n"), "t.txt:2", "not finite");
  EXPECT_ERROR_MENTIONS(stamps_of("0\n1\ninf\n"), "t.txt:3", "not finite");
  EXPECT_ERROR_MENTIONS(stamps_of("0\n1\n1\n"), "t.txt:3", "must increase");
  EXPECT_ERROR_MENTIONS(stamps_of("0\n2\n1\n"), "t.txt:3", "must increase");
}

}  // namespace
}  // namespace ddvnb
