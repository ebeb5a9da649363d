#pragma once
// Opening what frames come from besides a folder: a video file, or a live camera (a V4L2 device /dev/videoN, a
// camera index, or a GStreamer pipeline where OpenCV's GStreamer backend is present). What the libraries print
// while opening goes into the one-line error.
#include <string>

#include <opencv2/videoio.hpp>

namespace ddvnb {

// Throws Error naming the path unless its extension is one of a video container a bronchoscope or a grabber
// records (.avi, .mp4, .mov, .mkv, ...): FFmpeg would "decode" a text file as a video of its characters.
void CheckVideoExtension(const std::string& path);

// Whether `frames` names a camera rather than a recording: /dev/..., a camera index (digits), or a pipeline ('!').
bool IsCameraSource(const std::string& frames);

// With FFmpeg, and only FFmpeg where OpenCV has it: it reads every container a bronchoscope records, and the other
// backends (GStreamer where its plugins are installed) print over several lines when they fail, or hang. Error
// naming `path` unless it opens.
cv::VideoCapture OpenVideoFile(const std::string& path);

// Error naming `source` unless it opens (a pipeline without OpenCV's GStreamer backend says so).
cv::VideoCapture OpenCamera(const std::string& source);

}  // namespace ddvnb
