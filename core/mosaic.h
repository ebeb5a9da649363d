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

// Tiles equally sized BGR images row by row, `columns` per row, with a 2-pixel dark gutter; each tile resized to
// tile_size x tile_size first when tile_size > 0.
cv::Mat3b TileImages(const std::vector<cv::Mat3b>& images, int columns, int tile_size = 0);

}  // namespace ddvnb
