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

// Keys of the distortion coefficients, in the order of Camera::distortion (OpenCV's).
inline constexpr const char* kDistortionKeys[5] = {"k1", "k2", "p1", "p2", "k3"};

struct Camera {
  int width = 0, height = 0;                 // pixels
  double fx = 0, fy = 0, cx = 0, cy = 0;     // pixels
  double near_mm = 1.0, far_mm = 200.0;      // rendering clip range
  std::array<double, 5> distortion{};        // k1 k2 p1 p2 k3; all zero = none
  std::string mask_path;                     // optional PNG, non-zero = inside the scope's image area

  // Throws InvalidOptions naming `context` (a file name) and the field.
  void Check(const std::string& context = "camera") const;

  Eigen::Matrix3d K() const;
  bool HasDistortion() const;

  // Pixel (u, v) of a camera-frame point (z > 0).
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

// Reads the camera YAML of DESIGN.md: width, height, fx, fy, cx, cy required; near, far, k1, k2, p1, p2, k3,
// mask optional (mask relative to the YAML's folder). Errors name the file and the key.
Camera LoadCamera(const std::string& path);
// The same from a reader of that YAML; `path` names it and places a relative mask.
Camera ReadCamera(const ConfigReader& reader, const std::string& path);
// Writes it atomically, in the same keys.
void SaveCamera(const Camera& camera, const std::string& path);

}  // namespace ddvnb
