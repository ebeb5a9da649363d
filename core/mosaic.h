#pragma once
// Pictures of results: depth maps in colour and tiled mosaics (frame | depth | error ...), for previews,
// training epochs and tracking reports.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace ddvnb {

// Depth (mm, 0 = invalid) to a BGR image: near is warm, far is cool (OpenCV's TURBO map over [0, z_max]);
// invalid pixels are black.
cv::Mat3b ColorizeDepth(const cv::Mat1f& depth_mm, double z_max_mm);

// |estimate - truth| (mm) to a BGR heat map (OpenCV's INFERNO over [0, max_error_mm]), the truth clamped at z_max as
// the nets see it; black where the truth is invalid.
cv::Mat3b ColorizeDepthError(const cv::Mat1f& estimate_mm, const cv::Mat1f& truth_mm, double z_max_mm,
                             double max_error_mm = 20);

// `picks` frame indices spread evenly over [0, frames - 1], the first and the last included (fewer when there are
// fewer frames): the rows of a mosaic of a sequence.
std::vector<int> EvenlySpacedFrames(int frames, int picks);

// Tiles equally sized BGR images row by row, `columns` per row, with a 2-pixel dark gutter; each tile resized to
// tile_size x tile_size first when tile_size > 0.
cv::Mat3b TileImages(const std::vector<cv::Mat3b>& images, int columns, int tile_size = 0);

}  // namespace ddvnb
