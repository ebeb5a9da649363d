#include "core/video_input.h"

#include <fstream>

#include <gtest/gtest.h>

#include <opencv2/videoio/registry.hpp>

#include "core/error.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

TEST(VideoInput, ACameraIsADeviceAnIndexOrAPipeline) {
  for (const char* camera : {"/dev/video0", "0", "12", "videotestsrc ! appsink"}) EXPECT_TRUE(IsCameraSource(camera)) << camera;
  for (const char* recording : {"seq/rgb", "clip.mp4", "", "0.avi", "-1", "/data/dev/seq"})
    EXPECT_FALSE(IsCameraSource(recording)) << recording;
}

TEST(VideoInput, AVideoFileIsKnownByItsExtension) {
  EXPECT_NO_THROW(CheckVideoExtension("clip.MP4"));
  EXPECT_ERROR_MENTIONS(CheckVideoExtension("notes.txt"), "notes.txt", "not a frames folder nor a video", ".txt");
  EXPECT_ERROR_MENTIONS(OpenVideoFile("/no/such/clip.avi"), "/no/such/clip.avi", "no such");
  const testing::TempDir dir;
  std::ofstream(dir.Path("notes.mp4")) << "a study's notes\n";
  EXPECT_ERROR_MENTIONS(OpenVideoFile(dir.Path("notes.mp4")), "notes.mp4", "cannot open as a video");
}

TEST(VideoInput, ACameraThatIsNotThereIsAnErrorNamingIt) {
  EXPECT_ERROR_MENTIONS(OpenCamera("/dev/video97"), "/dev/video97", "no such camera device");
  EXPECT_ERROR_MENTIONS(OpenCamera("97"), "camera 97", "cannot open");
  EXPECT_ERROR_MENTIONS(OpenCamera("seq/rgb"), "seq/rgb", "not a camera");
  if (cv::videoio_registry::hasBackend(cv::CAP_GSTREAMER))
    EXPECT_ERROR_MENTIONS(OpenCamera("videotestsrc ! fakesink"), "videotestsrc ! fakesink", "appsink");
  else
    EXPECT_ERROR_MENTIONS(OpenCamera("videotestsrc ! appsink"), "no GStreamer backend");
}

}  // namespace
}  // namespace ddvnb
