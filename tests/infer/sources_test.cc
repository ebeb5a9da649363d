#include "infer/sources.h"

#include <fstream>

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "core/frame_preparation.h"
#include "core/frame_store.h"
#include "core/image_io.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

constexpr int kSide = 64, kFrames = 6;

Camera SquareCamera() {
  Camera camera;
  camera.width = camera.height = kSide;
  camera.fx = camera.fy = 26.1;
  camera.cx = camera.cy = (kSide - 1) / 2.0;
  return camera;
}

// Frame i: a lumen-like dark disc that moves to the right on a textured wall; frames are far apart in content.
cv::Mat3b SyntheticFrame(int i) {
  cv::Mat3b frame(kSide, kSide);
  for (int y = 0; y < kSide; ++y)
    for (int x = 0; x < kSide; ++x)
      frame(y, x) = cv::Vec3b(60 + 2 * x, 80 + y, 150 + ((x / 8 + y / 8) % 2) * 40);
  cv::circle(frame, {12 + 8 * i, kSide / 2}, 10, cv::Scalar(10, 10, 30), cv::FILLED, cv::LINE_AA);
  return frame;
}

ResnetGenerator NarrowDepthNet() {
  torch::manual_seed(3);
  ResnetGeneratorOptions options;
  options.ngf = 4;
  options.n_blocks = 1;
  return ResnetGenerator(options);
}

double MeanAbsDifference(const cv::Mat& a, const cv::Mat& b) { return cv::mean(cv::abs(a - b))[0]; }

TEST(NetworkDepthSource, AVideoGivesTheFramesAndDepthOfTheSameFramesFolder) {
  const testing::TempDir dir;
  const std::string video_path = dir.Path("clip.avi");
  cv::VideoWriter video(video_path, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30,
                        {kSide, kSide}, {cv::VIDEOWRITER_PROP_QUALITY, 100});
  ASSERT_TRUE(video.isOpened());
  std::filesystem::create_directories(dir.Path("rgb"));
  for (int i = 0; i < kFrames; ++i) {
    WriteImage(dir.Path("rgb/" + FrameName(i)), SyntheticFrame(i));
    video.write(SyntheticFrame(i));
  }
  video.release();

  const ResnetGenerator net = NarrowDepthNet();
  NetworkDepthSource from_folder(dir.Path("rgb"), SquareCamera(), net, kSide, 150, torch::kCPU);
  NetworkDepthSource from_video(video_path, SquareCamera(), net, kSide, 150, torch::kCPU);
  ASSERT_EQ(from_video.Frames(), kFrames);
  ASSERT_EQ(from_folder.Frames(), kFrames);
  for (int i = 0; i < kFrames; ++i) {
    // JPEG at quality 100 is close, and frame i of the video is frame i of the folder, not a neighbour; so is
    // its depth map (a random net magnifies JPEG's small changes, so nearest, not equal).
    const double same = MeanAbsDifference(from_video.Frame(i), from_folder.Frame(i));
    const cv::Mat1f video_depth = from_video.Depth(i);
    const double same_depth = MeanAbsDifference(video_depth, from_folder.Depth(i));
    EXPECT_LT(same, 3.0) << "frame " << i;
    for (int j : {i - 1, i + 1}) {
      if (j < 0 || j >= kFrames) continue;
      EXPECT_GT(MeanAbsDifference(from_video.Frame(i), from_folder.Frame(j)), 2 * same) << i << " vs " << j;
      EXPECT_GT(MeanAbsDifference(video_depth, from_folder.Depth(j)), same_depth) << i << " vs " << j;
    }
  }
}

// A folder is decoded on every thread the process has; frame i is still file i, as one Prepare makes it.
TEST(LoadPreparedFrames, AFolderLoadedOnTwoThreadsIsItsFramesInOrder) {
  const testing::TempDir dir;
  std::filesystem::create_directories(dir.Path("rgb"));
  const int frames = 23;
  for (int i = 0; i < frames; ++i) WriteImage(dir.Path("rgb/" + FrameName(i)), SyntheticFrame(i % 7));
  const int threads = at::get_num_threads();
  at::set_num_threads(2);
  const std::vector<cv::Mat3b> loaded = LoadPreparedFrames(dir.Path("rgb"), FramePreparer(SquareCamera(), 32));
  at::set_num_threads(threads);
  const FramePreparer preparer(SquareCamera(), 32);
  ASSERT_EQ(int(loaded.size()), frames);
  for (int i = 0; i < frames; ++i)
    EXPECT_EQ(cv::norm(loaded[i], preparer.Prepare(SyntheticFrame(i % 7), "frame"), cv::NORM_INF), 0.0) << i;
}

TEST(NetworkDepthSource, AFrameFacesTheWallWhenItShowsNoLumenInsideTheScopeMask) {
  // The scope's image leaves out the top 16 rows, black in every frame: outside the mask they are no lumen.
  const testing::TempDir dir;
  cv::Mat1b mask(kSide, kSide, uchar(255));
  mask.rowRange(0, 16).setTo(0);
  WriteImage(dir.Path("mask.png"), mask);
  Camera camera = SquareCamera();
  camera.mask_path = dir.Path("mask.png");
  cv::Mat3b wall(kSide, kSide, cv::Vec3b(90, 110, 170));
  wall.rowRange(0, 16).setTo(cv::Vec3b(0, 0, 0));
  cv::Mat3b lumen = SyntheticFrame(3);
  lumen.rowRange(0, 16).setTo(cv::Vec3b(0, 0, 0));
  NetworkDepthSource source(std::make_shared<RecordedFrames>(std::vector<cv::Mat3b>{wall, lumen}), camera,
                            NarrowDepthNet(), kSide, 150, torch::kCPU);
  EXPECT_TRUE(source.FacesWall(0));
  EXPECT_FALSE(source.FacesWall(1));
}

TEST(NetworkDepthSource, AVideoOfAnotherSizeOrNoneIsAnErrorNamingIt) {
  const testing::TempDir dir;
  const std::string video_path = dir.Path("wide.avi");
  cv::VideoWriter video(video_path, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30,
                        {kSide + 16, kSide});
  ASSERT_TRUE(video.isOpened());
  video.write(cv::Mat3b(kSide, kSide + 16, cv::Vec3b(90, 90, 90)));
  video.release();
  EXPECT_ERROR_MENTIONS(NetworkDepthSource(video_path, SquareCamera(), NarrowDepthNet(), kSide, 150, torch::kCPU),
                        "wide.avi frame 0", "80x64", "64x64");
  EXPECT_ERROR_MENTIONS(
      NetworkDepthSource(dir.Path("missing.avi"), SquareCamera(), NarrowDepthNet(), kSide, 150, torch::kCPU),
      "missing.avi", "no such");
  std::ofstream(dir.Path("empty.avi")).flush();
  EXPECT_ERROR_MENTIONS(
      NetworkDepthSource(dir.Path("empty.avi"), SquareCamera(), NarrowDepthNet(), kSide, 150, torch::kCPU),
      "empty.avi", "cannot open");
}

// FFmpeg's tty decoder made a video of a text file's characters, which was then tracked, exit 0.
TEST(NetworkDepthSource, AFileThatIsNoVideoFormatIsRefusedByItsName) {
  const testing::TempDir dir;
  std::ofstream(dir.Path("notes.txt")) << "a study's notes\n";
  EXPECT_ERROR_MENTIONS(
      NetworkDepthSource(dir.Path("notes.txt"), SquareCamera(), NarrowDepthNet(), kSide, 150, torch::kCPU),
      "notes.txt", "not a frames folder nor a video", ".txt");
  std::ofstream(dir.Path("notes.mp4")) << "a study's notes\n";  // named as a video, it does not open as one
  EXPECT_ERROR_MENTIONS(
      NetworkDepthSource(dir.Path("notes.mp4"), SquareCamera(), NarrowDepthNet(), kSide, 150, torch::kCPU),
      "notes.mp4", "cannot open as a video");
}

}  // namespace
}  // namespace ddvnb
