#pragma once
// How every net input frame is made from a camera frame (DESIGN.md): undistorted with the camera's lens model (to
// its undistorted camera: the same K unless camera.yaml sets the undistorted focal lengths), pixels outside the scope mask (drawn on the raw frame, undistorted with it) zeroed, then
// centre-cropped and resized to the square input. One implementation for
// training and inference, so the nets see the same frames in both.
#include <string>

#include <opencv2/core.hpp>

#include "core/camera.h"

namespace ddvnb {

// The scope mask camera.yaml names (camera.mask_path), at the camera's size; empty when it names none. Throws Error
// "<mask>: mask is WxH but <camera_name> is WxH" when the sizes differ, or naming the file when it is unreadable.
cv::Mat1b ReadScopeMask(const Camera& camera, const std::string& camera_name = "the camera");

class FramePreparer {
 public:
  // Reads camera.mask_path when set; throws Error naming it when its size differs from the camera.
  FramePreparer(const Camera& camera, int size);
  // A BGR frame at the camera's size -> size x size; `name` (file, or video and frame) goes into errors.
  cv::Mat3b Prepare(const cv::Mat& frame_bgr, const std::string& name) const;
  // A true depth map of a raw frame (mm, camera z, at the camera's size) on the prepared frame's pixels:
  // undistorted (bilinear on a surface, nearest across an edge: a depth is not blended across one) and
  // centre-cropped and resized, nearest; the mask is left to the caller. `name` goes into errors.
  cv::Mat1f PrepareDepth(const cv::Mat1f& depth_mm, const std::string& name) const;
  // The camera of the prepared frames: the undistorted camera's, square.
  const Camera& SquareCamera() const { return square_; }
  // size x size, 255 inside the scope image; empty when the camera has no mask.
  const cv::Mat1b& SquareMask() const { return square_mask_; }

 private:
  Camera camera_, square_;
  cv::Mat undistort_x_, undistort_y_;  // computed once: remap per frame (cv::undistort would recompute them)
  cv::Mat1b mask_, square_mask_;
  int size_;
};

}  // namespace ddvnb
