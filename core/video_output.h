#pragma once
// Frames written as a video, as a bronchoscope's video processor records them: tracking a coded video is not
// tracking its frames (motion-compensated coding breaks the flow where frame-by-frame JPEG does not;
// docs/performance.md), so evaluations make one from a rendered sequence.
#include <string>
#include <vector>

namespace ddvnb {

struct VideoOutputOptions {
  // FourCC: avc1 (H.264, libx264's defaults: CRF 23), mp4v (MPEG-4 part 2), MJPG (frame by frame) or FFV1 (lossless)
  std::string codec = "mp4v";
  double fps = 30;
  void Check(const std::string& context) const;
};

// Writes the frames (image files of one size, in order) to `path` (a video extension: .mp4, .avi, .mkv, ...)
// atomically: an interrupted run leaves no file at `path`. Error naming the path, or the frame of another size.
void WriteVideo(const std::vector<std::string>& frame_files, const std::string& path,
                const VideoOutputOptions& options);

}  // namespace ddvnb
