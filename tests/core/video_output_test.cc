#include "core/video_output.h"

#include <filesystem>

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "core/image_io.h"
#include "core/video_input.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

// Frame i: a textured wall with a bright disc at a place of its own, so neighbours differ.
cv::Mat3b Frame(int i) {
  cv::Mat3b frame(48, 64);
  for (int y = 0; y < frame.rows; ++y)
    for (int x = 0; x < frame.cols; ++x)
      frame(y, x) = cv::Vec3b(40 + 2 * x, 60 + 3 * y, 120 + ((x / 4 + y / 4) % 2) * 50);
  cv::circle(frame, {8 + 6 * i, 24}, 6, cv::Scalar(230, 230, 240), cv::FILLED);
  return frame;
}

std::vector<std::string> WriteFrames(const testing::TempDir& dir, int frames) {
  std::filesystem::create_directories(dir.Path("rgb"));
  for (int i = 0; i < frames; ++i) WriteImage(dir.Path("rgb/" + FrameName(i)), Frame(i));
  return ListFrames(dir.Path("rgb"));
}

// Read back, a lossless video is its frames exactly; a coded one is near frame i, not a neighbour.
TEST(VideoOutput, AVideoReadBackIsItsFramesInOrder) {
  const testing::TempDir dir;
  const std::vector<std::string> files = WriteFrames(dir, 8);
  for (const char* codec : {"FFV1", "mp4v", "avc1"}) {
    const std::string path = dir.Path(std::string("clip-") + codec + (codec[0] == 'F' ? ".mkv" : ".mp4"));
    VideoOutputOptions options;
    options.codec = codec;
    WriteVideo(files, path, options);
    cv::VideoCapture video = OpenVideoFile(path);
    int i = 0;
    for (cv::Mat frame; video.read(frame); ++i) {
      ASSERT_LT(i, 8) << codec;
      const auto mean_difference = [&](const cv::Mat& other) {
        return cv::norm(frame, other, cv::NORM_L1) / (3.0 * frame.total());  // per channel
      };
      const double error = mean_difference(Frame(i));
      if (codec[0] == 'F') {
        EXPECT_EQ(error, 0.0) << codec << " frame " << i;
      } else {
        EXPECT_LT(error, 8.0) << codec << " frame " << i;  // grey levels, of 255
        if (i > 0) {
          EXPECT_GT(mean_difference(Frame(i - 1)), 1.5 * error) << codec << " frame " << i;
        }
      }
    }
    EXPECT_EQ(i, 8) << codec;
  }
}

TEST(VideoOutput, BadInputIsAnErrorNamingItAndLeavesNoFile) {
  const testing::TempDir dir;
  std::vector<std::string> files = WriteFrames(dir, 3);
  VideoOutputOptions options;
  EXPECT_ERROR_MENTIONS(WriteVideo({}, dir.Path("a.mp4"), options), "a.mp4", "no frames");
  EXPECT_ERROR_MENTIONS(WriteVideo(files, dir.Path("a.txt"), options), "a.txt", "video");
  options.codec = "H265";
  EXPECT_ERROR_MENTIONS(WriteVideo(files, dir.Path("a.mp4"), options), "codec", "mp4v");
  options = VideoOutputOptions();
  WriteImage(dir.Path("rgb/" + FrameName(3)), cv::Mat3b(10, 10, cv::Vec3b(1, 2, 3)));
  files = ListFrames(dir.Path("rgb"));
  EXPECT_ERROR_MENTIONS(WriteVideo(files, dir.Path("b.mp4"), options), FrameName(3), "10x10", "64x48");
  EXPECT_FALSE(std::filesystem::exists(dir.Path("b.mp4")));
  for (const auto& entry : std::filesystem::directory_iterator(dir.Path("")))
    EXPECT_EQ(entry.path().filename().string().find("b."), std::string::npos) << entry.path();
}

}  // namespace
}  // namespace ddvnb
