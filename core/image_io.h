#pragma once
// Image and depth files of DESIGN.md: 8-bit colour PNG frames, 16-bit depth PNG with value =
// round(depth_mm * depth_scale), 0 = invalid. In memory, colour is OpenCV's BGR (CV_8UC3) and depth is
// camera-space z in mm (CV_32F, 0 = invalid). Writes are atomic.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace ddvnb {

inline constexpr char kPngSignature[] = "\x89PNG\r\n\x1a\n";

// Throws Error naming the path unless `bytes` are a PNG whose chunks are whole, pass their CRCs and end in IEND.
// Every PNG is checked so before it is decoded: libpng would print its complaint about a truncated or damaged file
// on stderr beside the one-line error.
void CheckPngChunks(const std::string& bytes, const std::string& path);


inline constexpr double kDepthScale = 100.0;                       // 0.01 mm steps
inline constexpr double kMaxStorableDepthMm = 65535 / kDepthScale;  // 655.35 mm

// Throws Error naming the path when the file is missing, truncated or not a 16-bit one-channel PNG.
cv::Mat1f ReadDepthPng(const std::string& path, double depth_scale = kDepthScale);
// ReadDepthPng that also throws, naming the path and both sizes, when the map is not width x height.
cv::Mat1f ReadDepthPngOfSize(const std::string& path, int width, int height);
// Pixels deeper than the 16-bit range are written as 0 (invalid); returns how many. Non-finite or
// non-positive depths are written as 0 too (they are invalid already).
int WriteDepthPng(const std::string& path, const cv::Mat1f& depth_mm, double depth_scale = kDepthScale);

// 8-bit colour (grey files are expanded to three channels); throws Error naming the path.
cv::Mat3b ReadColorImage(const std::string& path);
// Any 8-bit 1- or 3-channel image, encoded by the extension (PNG for frames).
void WriteImage(const std::string& path, const cv::Mat& image);

// The network input of DESIGN.md: the centred square crop of side min(width, height), resized to size x size
// with `interpolation` (cv::INTER_AREA for frames, cv::INTER_NEAREST for depth and masks, which must not blend
// invalid pixels into valid ones). Camera::CenterSquare gives the matching intrinsics.
cv::Mat CenterSquareResize(const cv::Mat& image, int size, int interpolation);

// Frame file name for index i: "000042.png".
std::string FrameName(int index);
// The file name's extension, lower-cased (".PNG" is ".png"); "" when it has none.
std::string LowercaseExtension(const std::string& path);
// DIR/000000.png, 000001.png, ... in order; a gap in the numbering or an empty folder is an Error naming it.
std::vector<std::string> ListFrames(const std::string& dir);
// The sequence folders (DESIGN.md's layout) below `root`, sorted: those holding every entry of
// `entries` (a trailing '/' asks for a folder, e.g. {"rgb/", "camera.yaml"}). Throws naming the root when it is
// not a folder or holds no such sequence.
std::vector<std::string> FindSequenceFolders(const std::string& root, const std::vector<std::string>& entries);

// Single-channel 8-bit mask (non-zero = inside); throws when the file is unreadable.
cv::Mat1b ReadMask(const std::string& path);

}  // namespace ddvnb
