#include "core/mosaic.h"

#include <algorithm>

#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace ddvnb {

cv::Mat3b ColorizeDepth(const cv::Mat1f& depth_mm, double z_max_mm) {
  cv::Mat1b scaled;
  depth_mm.convertTo(scaled, CV_8U, 255.0 / z_max_mm);
  cv::Mat3b color;
  cv::applyColorMap(255 - scaled, color, cv::COLORMAP_TURBO);
  color.setTo(cv::Scalar(0, 0, 0), depth_mm <= 0);
  return color;
}

cv::Mat3b ColorizeDepthError(const cv::Mat1f& estimate_mm, const cv::Mat1f& truth_mm, double z_max_mm,
                             double max_error_mm) {
  if (estimate_mm.size() != truth_mm.size())
    throw Error(Cat("mosaic: an estimate of ", estimate_mm.cols, "x", estimate_mm.rows, " against a truth of ",
                    truth_mm.cols, "x", truth_mm.rows));
  const cv::Mat1f error = cv::abs(estimate_mm - cv::min(truth_mm, float(z_max_mm)));
  cv::Mat1b scaled;
  error.convertTo(scaled, CV_8U, 255.0 / max_error_mm);
  cv::Mat3b heat;
  cv::applyColorMap(scaled, heat, cv::COLORMAP_INFERNO);
  heat.setTo(cv::Scalar(0, 0, 0), truth_mm <= 0);
  return heat;
}

std::vector<int> EvenlySpacedFrames(int frames, int picks) {
  std::vector<int> indices;
  const int n = std::min(frames, picks);
  for (int k = 0; k < n; ++k) indices.push_back(n == 1 ? 0 : k * (frames - 1) / (n - 1));
  return indices;
}

cv::Mat3b TileImages(const std::vector<cv::Mat3b>& images, int columns, int tile_size) {
  if (images.empty() || columns < 1) throw Error("mosaic: nothing to tile");
  const cv::Size tile = tile_size > 0 ? cv::Size(tile_size, tile_size) : images[0].size();
  constexpr int kGutter = 2;
  const int rows = (static_cast<int>(images.size()) + columns - 1) / columns;
  cv::Mat3b mosaic(rows * (tile.height + kGutter) - kGutter, columns * (tile.width + kGutter) - kGutter,
                   cv::Vec3b(24, 24, 24));
  for (size_t i = 0; i < images.size(); ++i) {
    cv::Mat3b resized;
    if (images[i].size() == tile) {
      resized = images[i];
    } else {
      cv::resize(images[i], resized, tile, 0, 0, cv::INTER_AREA);
    }
    const int r = static_cast<int>(i) / columns, c = static_cast<int>(i) % columns;
    resized.copyTo(mosaic(cv::Rect(c * (tile.width + kGutter), r * (tile.height + kGutter), tile.width, tile.height)));
  }
  return mosaic;
}

}  // namespace ddvnb
