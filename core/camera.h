#pragma once
// Pinhole camera of DESIGN.md: OpenCV frame (x right, y down, z forward), pixel centres at integer
// coordinates, K at the working resolution, optional OpenCV distortion (k1 k2 p1 p2 k3) and scope mask.
#include <array>
#include <string>

#include <Eigen/Core>

namespace ddvnb {

class ConfigReader;

// The largest image side a camera may have, in pixels.
inline constexpr int kMaxImageSide = 8192;

// The lens, camera.yaml's `distortion_model`: OpenCV's radial-tangential model (`radtan`, the default; `none` is it
// without coefficients) or its fisheye model (`fisheye`: equidistant, theta_d = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 + k4 theta^8)).
enum class LensModel { kRadialTangential, kFisheye };

// Keys of the distortion coefficients, in the order of Camera::distortion (OpenCV's): radial-tangential ...
inline constexpr const char* kDistortionKeys[5] = {"k1", "k2", "p1", "p2", "k3"};
// ... and fisheye (the fifth stays 0).
inline constexpr const char* kFisheyeKeys[4] = {"k1", "k2", "k3", "k4"};

struct Camera {
  int width = 0, height = 0;                 // pixels
  double fx = 0, fy = 0, cx = 0, cy = 0;     // pixels
  double near_mm = 1.0, far_mm = 200.0;      // rendering clip range
  LensModel lens = LensModel::kRadialTangential;
  // radtan: k1 k2 p1 p2 k3, all zero = none; fisheye: k1 k2 k3 k4, all zero = the equidistant lens
  std::array<double, 5> distortion{};
  // The focal lengths of the undistorted frames (camera.yaml's `undistorted_fx`, `undistorted_fy`: OpenCV's new
  // camera matrix, the principal point kept), so that a wide lens is undistorted to the pinhole the nets were
  // trained for rather than to its own focal length; 0 = fx, fy. Only with a lens.
  double undistorted_fx = 0, undistorted_fy = 0;
  std::string mask_path;                     // optional PNG, non-zero = inside the scope's image area

  // Throws InvalidOptions naming `context` (a file name) and the field.
  void Check(const std::string& context = "camera") const;

  Eigen::Matrix3d K() const;
  bool HasDistortion() const;

  // Through the lens, on normalised image points (x / z, y / z): where an ideal (pinhole) point is seen, and the
  // ideal point of a seen one (by Newton's method; a point beyond the model's fold stays where it stops).
  Eigen::Vector2d Distort(const Eigen::Vector2d& ideal) const;
  Eigen::Vector2d Undistort(const Eigen::Vector2d& distorted) const;
  // The camera of its undistorted frames (FramePreparer's): no distortion, the undistorted focal lengths.
  Camera Undistorted() const;

  // Pixel (u, v) of a camera-frame point (z > 0), pinhole (frames are undistorted before anything reads them).
  Eigen::Vector2d Project(const Eigen::Vector3d& point_in_cam) const;
  // Camera-frame point at camera-space depth z (not ray length) through pixel (u, v).
  Eigen::Vector3d BackProject(const Eigen::Vector2d& pixel, double depth_mm) const;
  // Direction K^-1 (u, v, 1): the ray through the pixel, with z = 1.
  Eigen::Vector3d Ray(const Eigen::Vector2d& pixel) const { return BackProject(pixel, 1.0); }

  // Same optics at width * scale_x by height * scale_y pixels (integer centres: c' = s (c + 0.5) - 0.5).
  Camera Resized(int new_width, int new_height) const;
  // The camera of the crop of `crop_width` x `crop_height` pixels starting at pixel (x0, y0).
  Camera Cropped(int x0, int y0, int crop_width, int crop_height) const;
  // The centred square crop of side min(width, height), resized to size x size: the network input.
  Camera CenterSquare(int size) const;
};

// Reads the camera YAML of DESIGN.md: width, height, fx, fy, cx, cy required; near, far, distortion_model (none,
// radtan (the default) or fisheye), its coefficients (radtan: k1, k2, p1, p2, k3; fisheye: k1, k2, k3, k4; none:
// no keys), mask optional (mask relative to the YAML's folder). Errors name the file and the key.
Camera LoadCamera(const std::string& path);
// The same from a reader of that YAML; `path` names it and places a relative mask.
Camera ReadCamera(const ConfigReader& reader, const std::string& path);
// Writes it atomically, in the same keys.
void SaveCamera(const Camera& camera, const std::string& path);

}  // namespace ddvnb
