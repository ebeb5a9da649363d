#include "core/frame_preparation.h"

#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/image_io.h"

namespace ddvnb {

cv::Mat1b ReadScopeMask(const Camera& camera, const std::string& camera_name) {
  if (camera.mask_path.empty()) return cv::Mat1b();
  const cv::Mat1b mask = ReadMask(camera.mask_path);
  if (mask.cols != camera.width || mask.rows != camera.height)
    throw Error(Cat(camera.mask_path, ": mask is ", mask.cols, "x", mask.rows, " but ", camera_name, " is ",
                    camera.width, "x", camera.height));
  return mask;
}

FramePreparer::FramePreparer(const Camera& camera, int size)
    : camera_(camera), square_(camera.Undistorted().CenterSquare(size)), size_(size) {
  if (camera.HasDistortion()) {
    // For each undistorted pixel (of the undistorted camera), where the lens put it in the raw frame.
    const Camera undistorted = camera.Undistorted();
    undistort_x_.create(camera.height, camera.width, CV_32F);
    undistort_y_.create(camera.height, camera.width, CV_32F);
    for (int v = 0; v < camera.height; ++v)
      for (int u = 0; u < camera.width; ++u) {
        const Eigen::Vector2d seen =
            camera.Distort({(u - undistorted.cx) / undistorted.fx, (v - undistorted.cy) / undistorted.fy});
        undistort_x_.at<float>(v, u) = static_cast<float>(camera.fx * seen.x() + camera.cx);
        undistort_y_.at<float>(v, u) = static_cast<float>(camera.fy * seen.y() + camera.cy);
      }
  }
  mask_ = ReadScopeMask(camera);
  if (mask_.empty()) return;
  if (camera.HasDistortion()) {
    cv::Mat1b undistorted;
    cv::remap(mask_, undistorted, undistort_x_, undistort_y_, cv::INTER_NEAREST, cv::BORDER_CONSTANT, 0);
    mask_ = undistorted;
  }
  square_mask_ = CenterSquareResize(mask_, size, cv::INTER_NEAREST);
}

cv::Mat3b FramePreparer::Prepare(const cv::Mat& frame_bgr, const std::string& name) const {
  if (frame_bgr.cols != camera_.width || frame_bgr.rows != camera_.height)
    throw Error(Cat(name, ": frame is ", frame_bgr.cols, "x", frame_bgr.rows, " but the camera is ", camera_.width, "x",
                    camera_.height));
  if (frame_bgr.type() != CV_8UC3) throw Error(Cat(name, ": frame is not 8-bit colour"));
  cv::Mat image = frame_bgr;
  if (!undistort_x_.empty()) {
    cv::Mat undistorted;
    cv::remap(image, undistorted, undistort_x_, undistort_y_, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar());
    image = undistorted;
  }
  if (!mask_.empty()) {
    cv::Mat masked = cv::Mat::zeros(image.size(), image.type());
    image.copyTo(masked, mask_);
    image = masked;
  }
  return CenterSquareResize(image, size_, cv::INTER_AREA);
}

cv::Mat1f FramePreparer::PrepareDepth(const cv::Mat1f& depth_mm, const std::string& name) const {
  if (depth_mm.cols != camera_.width || depth_mm.rows != camera_.height)
    throw Error(Cat(name, ": depth is ", depth_mm.cols, "x", depth_mm.rows, " but the camera is ", camera_.width,
                    "x", camera_.height));
  cv::Mat1f depth = depth_mm;
  if (!undistort_x_.empty()) {
    // Bilinear on a surface, nearest across an edge (a blend there is a point in mid-air): a pixel is
    // interpolated where the raw 3x3 around where it falls has depth everywhere, within kEdgeRatio of its nearest.
    // Nearest alone puts a neighbour's depth on this pixel's ray, which a wide lens's stretched periphery makes
    // a staircase (a warp of the virtual pairs was 3x the interpolation's error).
    cv::Mat1f linear, nearest, low, high;
    cv::remap(depth_mm, linear, undistort_x_, undistort_y_, cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0);
    cv::remap(depth_mm, nearest, undistort_x_, undistort_y_, cv::INTER_NEAREST, cv::BORDER_CONSTANT, 0);
    cv::erode(depth_mm, low, cv::Mat());
    cv::dilate(depth_mm, high, cv::Mat());
    cv::remap(low, low, undistort_x_, undistort_y_, cv::INTER_NEAREST, cv::BORDER_CONSTANT, 0);
    cv::remap(high, high, undistort_x_, undistort_y_, cv::INTER_NEAREST, cv::BORDER_CONSTANT, 0);
    constexpr float kEdgeRatio = 0.5f;
    for (int v = 0; v < nearest.rows; ++v)
      for (int u = 0; u < nearest.cols; ++u)
        if (low(v, u) > 0 && high(v, u) - low(v, u) <= kEdgeRatio * low(v, u)) nearest(v, u) = linear(v, u);
    depth = nearest;
  }
  return CenterSquareResize(depth, size_, cv::INTER_NEAREST);
}

}  // namespace ddvnb
