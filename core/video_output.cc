#include "core/video_output.h"

#include <cmath>

#include <opencv2/videoio.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/image_io.h"
#include "core/progress.h"
#include "core/stderr_capture.h"
#include "core/video_input.h"

namespace ddvnb {

void VideoOutputOptions::Check(const std::string& context) const {
  CheckOption(codec == "avc1" || codec == "mp4v" || codec == "MJPG" || codec == "FFV1", context, "codec",
              "must be avc1, mp4v, MJPG or FFV1", codec);
  CheckOption(std::isfinite(fps) && fps > 0 && fps <= 1000, context, "fps", "must be in (0, 1000]", fps);
}

void WriteVideo(const std::vector<std::string>& frame_files, const std::string& path,
                const VideoOutputOptions& options) {
  options.Check(path);
  CheckVideoExtension(path);
  if (frame_files.empty()) throw Error(Cat(path, ": no frames to write"));
  const cv::Mat3b first = ReadColorImage(frame_files.front());
  WriteAtomically(path, [&](const std::string& temporary) {
    cv::VideoWriter video;
    {
      StderrCapture library_output;  // what FFmpeg says when it refuses goes into the error
      const std::string& c = options.codec;
      if (!video.open(temporary, cv::CAP_FFMPEG, cv::VideoWriter::fourcc(c[0], c[1], c[2], c[3]), options.fps,
                      first.size())) {
        const std::string said = library_output.LastLine();
        throw Error(Cat(path, ": cannot write a ", c, " video", said.empty() ? "" : " (" + said + ")"));
      }
    }
    ProgressBar progress("video", int64_t(frame_files.size()), "frame");
    for (size_t i = 0; i < frame_files.size(); ++i) {
      const cv::Mat3b frame = i == 0 ? first : ReadColorImage(frame_files[i]);
      if (frame.size() != first.size())
        throw Error(Cat(frame_files[i], ": ", frame.cols, "x", frame.rows, " but the video's frames are ", first.cols,
                        "x", first.rows));
      video.write(frame);
      progress.Increment();
    }
    video.release();
    progress.Finish();
  });
}

}  // namespace ddvnb
