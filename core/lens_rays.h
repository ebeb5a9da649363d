#pragma once
// What each pixel of a camera's raw frame sees through its lens: the ray a renderer casts and a shader lights.
// Rendering through the lens itself (rather than rendering a pinhole and warping it) puts every pixel's depth and
// shade on the ray the real lens would give it, with nothing resampled.
#include <memory>

#include <opencv2/core.hpp>

#include "core/camera.h"

namespace ddvnb {

// Per pixel (u, v), the camera-frame direction with z = 1 that the lens maps onto it (K and Camera::Undistort);
// (0, 0, 0) where the lens model has none (beyond its fold: the pixel does not map back onto itself). Computed once
// per camera and shared: a renderer asks for it every frame. Thread-safe.
std::shared_ptr<const cv::Mat3f> LensRays(const Camera& camera);

}  // namespace ddvnb
