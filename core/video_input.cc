#include "core/video_input.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <vector>

#include <opencv2/core/utils/logger.hpp>
#include <opencv2/videoio/registry.hpp>

#include "core/error.h"
#include "core/image_io.h"
#include "core/stderr_capture.h"

namespace ddvnb {
namespace {

// Runs `open` with the libraries' output captured and OpenCV's log silenced; Error with `what` and the last line
// they printed unless the capture is open after it.
template <typename Open>
cv::VideoCapture OpenQuietly(const std::string& what, Open open) {
  StderrCapture library_output;
  const auto log_level = cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  cv::VideoCapture capture;
  open(capture);
  cv::utils::logging::setLogLevel(log_level);
  if (!capture.isOpened()) {
    const std::string line = library_output.LastLine();
    throw Error(Cat(what, line.empty() ? "" : " (" + line + ")"));
  }
  return capture;
}

}  // namespace

void CheckVideoExtension(const std::string& path) {
  static const std::vector<std::string> kVideo = {".avi", ".mp4", ".m4v", ".mov", ".mkv", ".mpg",
                                                  ".mpeg", ".wmv", ".webm", ".ts", ".mts", ".m2ts"};
  const std::string extension = LowercaseExtension(path);
  if (std::find(kVideo.begin(), kVideo.end(), extension) != kVideo.end()) return;
  std::string videos;
  for (const std::string& known : kVideo) videos += " " + known;
  throw Error(Cat(path, ": not a frames folder nor a video file (", extension.empty() ? "no extension" : extension,
                  "; videos:", videos, ")"));
}

bool IsCameraSource(const std::string& frames) {
  const bool digits = !frames.empty() && std::all_of(frames.begin(), frames.end(), [](unsigned char c) {
    return std::isdigit(c);
  });
  return digits || frames.rfind("/dev/", 0) == 0 || frames.find('!') != std::string::npos;
}

cv::VideoCapture OpenVideoFile(const std::string& path) {
  if (!std::filesystem::exists(path)) throw Error(Cat(path, ": no such frames folder or video"));
  CheckVideoExtension(path);
  // FFmpeg alone where OpenCV has it: a file it refuses is no video. GStreamer, asked next, reads no container FFmpeg
  // lacks, and OpenCV waits for its pipeline to start without a time limit.
  const int backend = cv::videoio_registry::hasBackend(cv::CAP_FFMPEG) ? cv::CAP_FFMPEG : cv::CAP_ANY;
  return OpenQuietly(Cat(path, ": cannot open as a video"),
                     [&](cv::VideoCapture& video) { video.open(path, backend); });
}

cv::VideoCapture OpenCamera(const std::string& source) {
  if (!IsCameraSource(source)) throw Error(Cat(source, ": not a camera (/dev/videoN, an index, or a pipeline)"));
  if (source.find('!') != std::string::npos) {
    if (!cv::videoio_registry::hasBackend(cv::CAP_GSTREAMER))
      throw Error(Cat(source, ": a GStreamer pipeline, but this OpenCV has no GStreamer backend"));
    return OpenQuietly(Cat(source, ": GStreamer cannot start this pipeline (it must end in appsink)"),
                       [&](cv::VideoCapture& camera) { camera.open(source, cv::CAP_GSTREAMER); });
  }
  if (source.rfind("/dev/", 0) == 0) {
    if (!std::filesystem::exists(source)) throw Error(Cat(source, ": no such camera device"));
    return OpenQuietly(Cat(source, ": cannot open as a V4L2 camera"),
                       [&](cv::VideoCapture& camera) { camera.open(source, cv::CAP_V4L2); });
  }
  return OpenQuietly(Cat("camera ", source, ": cannot open (no camera of that index?)"),
                     [&](cv::VideoCapture& camera) { camera.open(std::stoi(source), cv::CAP_ANY); });
}

}  // namespace ddvnb
