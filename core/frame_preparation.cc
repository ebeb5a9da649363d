#include "core/frame_preparation.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/image_io.h"

namespace ddvnb {

FramePreparer::FramePreparer(const Camera& camera, int size)
    : camera_(camera), square_(camera.CenterSquare(size)), size_(size) {
  if (camera.mask_path.empty()) return;
  mask_ = ReadMask(camera.mask_path);
  if (mask_.cols != camera.width || mask_.rows != camera.height)
    throw Error(Cat(camera.mask_path, ": mask is ", mask_.cols, "x", mask_.rows, " but the camera is ", camera.width,
                    "x", camera.height));
  square_mask_ = CenterSquareResize(mask_, size, cv::INTER_NEAREST);
}

cv::Mat3b FramePreparer::Prepare(const cv::Mat& frame_bgr, const std::string& name) const {
  if (frame_bgr.cols != camera_.width || frame_bgr.rows != camera_.height)
    throw Error(Cat(name, ": frame is ", frame_bgr.cols, "x", frame_bgr.rows, " but the camera is ", camera_.width, "x",
                    camera_.height));
  if (frame_bgr.type() != CV_8UC3) throw Error(Cat(name, ": frame is not 8-bit colour"));
  cv::Mat image = frame_bgr;
  if (camera_.HasDistortion()) {
    cv::Mat undistorted;
    const cv::Matx33d k(camera_.fx, 0, camera_.cx, 0, camera_.fy, camera_.cy, 0, 0, 1);
    cv::undistort(image, undistorted, k, std::vector<double>(camera_.distortion.begin(), camera_.distortion.end()));
    image = undistorted;
  }
  if (!mask_.empty()) {
    cv::Mat masked = cv::Mat::zeros(image.size(), image.type());
    image.copyTo(masked, mask_);
    image = masked;
  }
  return CenterSquareResize(image, size_, cv::INTER_AREA);
}

}  // namespace ddvnb
