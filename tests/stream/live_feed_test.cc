#include "stream/live_feed.h"

#include <thread>

#include <gtest/gtest.h>

#include <opencv2/videoio.hpp>
#include <opencv2/videoio/registry.hpp>

#include "core/camera.h"
#include "core/error.h"
#include "core/image_io.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

constexpr int kSide = 32;

Camera SquareCamera(int side = kSide) {
  Camera camera;
  camera.width = camera.height = side;
  camera.fx = camera.fy = side;
  camera.cx = camera.cy = (side - 1) / 2.0;
  return camera;
}

// Frame k of a recording: every pixel k, so that a frame taken shows which it is.
cv::Mat3b FrameOf(int k, int side = kSide) { return cv::Mat3b(side, side, cv::Vec3b(k, k, k)); }

void WriteFolder(const std::string& folder, int frames, int side = kSide) {
  std::filesystem::create_directories(folder);
  for (int k = 0; k < frames; ++k) WriteImage(Cat(folder, "/", FrameName(k)), FrameOf(k, side));
}

std::vector<double> AtRate(int frames, double fps) {
  std::vector<double> stamps;
  for (int k = 0; k < frames; ++k) stamps.push_back(k / fps);
  return stamps;
}

// Takes frames as they come: none is dropped, each is held back until its time, and carries its timestamp.
TEST(LiveFeed, AReplayTakenAsItComesHoldsEachFrameUntilItsTime) {
  const testing::TempDir dir;
  WriteFolder(dir.Path("rgb"), 12);
  const std::vector<double> stamps = AtRate(12, 100);
  LiveFeed feed(dir.Path("rgb"), FramePreparer(SquareCamera(), kSide), stamps, "stamps", 0.0);
  std::vector<int> taken;
  for (std::optional<int> k = feed.Newest(-1); k; k = feed.Newest(*k)) {
    taken.push_back(*k);
    EXPECT_EQ(feed.Frame(*k)(5, 5), cv::Vec3b(*k, *k, *k)) << *k;
    EXPECT_EQ(feed.Timestamp(*k), stamps[*k]);
    if (*k > 0) {  // a lower bound by construction: the replay never delivers a frame early
      EXPECT_GE(std::chrono::duration<double>(feed.Arrived(*k) - feed.Arrived(0)).count(), stamps[*k] - 1e-6) << *k;
    }
  }
  const LiveFeedSummary summary = feed.Summary();
  EXPECT_EQ(summary.arrived, 12);
  EXPECT_EQ(summary.taken + summary.dropped, 12);
  EXPECT_EQ(static_cast<int>(taken.size()), summary.taken);
  EXPECT_EQ(taken.back(), 11);  // the newest is always there to take at the end
  EXPECT_LE(summary.Fps(), 100 * 1.001);
}

// A consumer slower than the feed takes the newest each time; the frames between are dropped and gone.
TEST(LiveFeed, ASlowConsumerGetsTheNewestFrameAndTheOnesBetweenAreDropped) {
  const testing::TempDir dir;
  WriteFolder(dir.Path("rgb"), 30);
  LiveFeed feed(dir.Path("rgb"), FramePreparer(SquareCamera(), kSide), {}, "", 1000.0);
  int last = -1, dropped = 0, taken = 0;
  while (true) {
    // Wait until at least two frames beyond the last have come (or the feed is over), then take the newest.
    while (feed.Count() < std::min(30, last + 3)) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    const int count_before = feed.Count();
    const std::optional<int> k = feed.Newest(last);
    if (!k) break;
    ASSERT_GT(*k, last);
    ASSERT_GE(*k, count_before - 1);  // the newest, not the next
    for (int skipped = last + 1; skipped < *k; ++skipped) EXPECT_FALSE(feed.Has(skipped)) << skipped;
    dropped += *k - last - 1;
    ++taken;
    feed.Release(*k);
    EXPECT_FALSE(feed.Has(*k));
    EXPECT_ERROR_MENTIONS(feed.Frame(*k), "frame", "no longer held");
    last = *k;
  }
  EXPECT_EQ(last, 29);
  EXPECT_GT(dropped, 0);
  EXPECT_EQ(feed.Summary().dropped, dropped);
  EXPECT_EQ(feed.Summary().taken, taken);
  EXPECT_EQ(taken + dropped, 30);
}

TEST(LiveFeed, AVideoIsReplayedAtItsOwnFrameRateUnlessTold) {
  const testing::TempDir dir;
  const std::string path = dir.Path("clip.avi");
  {
    cv::VideoWriter video(path, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 50,
                          cv::Size(kSide, kSide));
    ASSERT_TRUE(video.isOpened());
    for (int k = 0; k < 6; ++k) video.write(FrameOf(40 * k));
  }
  for (const double fps : {0.0, 200.0}) {
    LiveFeed feed(path, FramePreparer(SquareCamera(), kSide), {}, "", fps);
    int last = -1;
    for (std::optional<int> k = feed.Newest(-1); k; k = feed.Newest(*k)) {
      EXPECT_NEAR(feed.Timestamp(*k), *k / (fps > 0 ? fps : 50.0), 1e-9) << *k;
      last = *k;
    }
    EXPECT_EQ(last, 5);
    EXPECT_EQ(feed.Summary().arrived, 6);
  }
}

TEST(LiveFeed, WhatGoesWrongInTheCaptureIsAnErrorOnTheNextTake) {
  const testing::TempDir dir;
  WriteFolder(dir.Path("big"), 3, 2 * kSide);  // frames not of the camera's size
  LiveFeed wrong_size(dir.Path("big"), FramePreparer(SquareCamera(), kSide), {}, "", 1000.0);
  EXPECT_ERROR_MENTIONS(wrong_size.Newest(-1), "big", "frame 0");
  WriteFolder(dir.Path("rgb"), 5);
  LiveFeed few_stamps(dir.Path("rgb"), FramePreparer(SquareCamera(), kSide), AtRate(3, 1000), "stamps.txt", 0.0);
  EXPECT_ERROR_MENTIONS(
      [&] {
        for (std::optional<int> k = few_stamps.Newest(-1); k; k = few_stamps.Newest(*k)) {
        }
      }(),
      "stamps.txt", "3 timestamps for more than 3 frames");
  EXPECT_ERROR_MENTIONS(LiveFeed(dir.Path("rgb"), FramePreparer(SquareCamera(), kSide), {}, "", 0.0), "--fps",
                        "no frame rate");
  EXPECT_ERROR_MENTIONS(LiveFeed("/dev/video97", FramePreparer(SquareCamera(), kSide)), "/dev/video97", "no such");
}

// Destroyed mid-replay (a frame a second), it stops at once rather than after the recording.
TEST(LiveFeed, StopsWhenDestroyed) {
  const testing::TempDir dir;
  WriteFolder(dir.Path("rgb"), 100);
  const auto started = std::chrono::steady_clock::now();
  {
    LiveFeed feed(dir.Path("rgb"), FramePreparer(SquareCamera(), kSide), {}, "", 1.0);
    ASSERT_EQ(feed.Newest(-1), 0);
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(), 50.0);
}

TEST(LiveFeed, AGStreamerPipelineIsACamera) {
  if (!cv::videoio_registry::hasBackend(cv::CAP_GSTREAMER)) GTEST_SKIP() << "this OpenCV has no GStreamer backend";
  LiveFeed feed(Cat("videotestsrc num-buffers=8 ! video/x-raw,width=", kSide, ",height=", kSide,
                    ",framerate=100/1 ! videoconvert ! video/x-raw,format=BGR ! appsink"),
                FramePreparer(SquareCamera(), kSide));
  int last = -1;
  double last_stamp = -1e-9;
  for (std::optional<int> k = feed.Newest(-1); k; k = feed.Newest(*k)) {
    EXPECT_EQ(feed.Frame(*k).cols, kSide);
    EXPECT_GT(feed.Timestamp(*k), last_stamp) << *k;
    if (*k == 0) {
      EXPECT_EQ(feed.Timestamp(*k), 0.0);  // a camera's time runs from its first frame
    }
    last_stamp = feed.Timestamp(*k);
    last = *k;
  }
  EXPECT_EQ(last, 7);
}

}  // namespace
}  // namespace ddvnb
