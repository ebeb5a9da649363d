#include "core/camera.h"

#include <cmath>
#include <filesystem>

#include <yaml-cpp/yaml.h>

#include "core/atomic_file.h"
#include "core/config.h"
#include "core/error.h"

namespace ddvnb {

void Camera::Check(const std::string& context) const {
  // A bronchoscope's sensor is well under 8K; a typo'd size would end in an allocation failure, not a message.
  CheckOption(width > 0 && width <= kMaxImageSide, context, "width", Cat("must be in [1, ", kMaxImageSide, "]"), width);
  CheckOption(height > 0 && height <= kMaxImageSide, context, "height", Cat("must be in [1, ", kMaxImageSide, "]"),
              height);
  CheckOption(std::isfinite(fx) && fx > 0, context, "fx", "must be > 0", fx);
  CheckOption(std::isfinite(fy) && fy > 0, context, "fy", "must be > 0", fy);
  CheckOption(std::isfinite(cx), context, "cx", "must be finite", cx);
  CheckOption(std::isfinite(cy), context, "cy", "must be finite", cy);
  CheckOption(std::isfinite(near_mm) && near_mm > 0, context, "near", "must be > 0", near_mm);
  CheckOption(std::isfinite(far_mm) && far_mm > near_mm, context, "far", "must be > near", far_mm);
  CheckOption(far_mm < 655.35, context, "far", "must be < 655.35 mm (the 16-bit depth PNG range)", far_mm);
  for (int i = 0; i < 5; ++i) CheckOption(std::isfinite(distortion[i]), context, kDistortionKeys[i], "must be finite", distortion[i]);
}

Eigen::Matrix3d Camera::K() const {
  Eigen::Matrix3d k;
  k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return k;
}

bool Camera::HasDistortion() const {
  for (double c : distortion)
    if (c != 0.0) return true;
  return false;
}

Eigen::Vector2d Camera::Project(const Eigen::Vector3d& p) const {
  return {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy};
}

Eigen::Vector3d Camera::BackProject(const Eigen::Vector2d& pixel, double depth_mm) const {
  return {(pixel.x() - cx) / fx * depth_mm, (pixel.y() - cy) / fy * depth_mm, depth_mm};
}

Camera Camera::Resized(int new_width, int new_height) const {
  Camera out = *this;
  const double sx = double(new_width) / width, sy = double(new_height) / height;
  out.width = new_width;
  out.height = new_height;
  out.fx = sx * fx;
  out.fy = sy * fy;
  out.cx = sx * (cx + 0.5) - 0.5;
  out.cy = sy * (cy + 0.5) - 0.5;
  return out;
}

Camera Camera::Cropped(int x0, int y0, int crop_width, int crop_height) const {
  Camera out = *this;
  out.width = crop_width;
  out.height = crop_height;
  out.cx = cx - x0;
  out.cy = cy - y0;
  return out;
}

Camera Camera::CenterSquare(int size) const {
  const int side = std::min(width, height);
  return Cropped((width - side) / 2, (height - side) / 2, side, side).Resized(size, size);
}

Camera LoadCamera(const std::string& path) { return ReadCamera(ConfigReader::FromFile(path), path); }

Camera ReadCamera(const ConfigReader& reader, const std::string& path) {
  Camera camera;
  camera.width = reader.Get<int>("width");
  camera.height = reader.Get<int>("height");
  camera.fx = reader.Get<double>("fx");
  camera.fy = reader.Get<double>("fy");
  camera.cx = reader.Get<double>("cx");
  camera.cy = reader.Get<double>("cy");
  camera.near_mm = reader.Get<double>("near", camera.near_mm);
  camera.far_mm = reader.Get<double>("far", camera.far_mm);
  for (int i = 0; i < 5; ++i) camera.distortion[i] = reader.Get<double>(kDistortionKeys[i], 0.0);
  const std::string mask = reader.Get<std::string>("mask", "");
  if (!mask.empty()) {
    const std::filesystem::path mask_path(mask);
    camera.mask_path = mask_path.is_absolute() ? mask : (std::filesystem::path(path).parent_path() / mask_path).string();
  }
  reader.CheckNoUnknownKeys();
  camera.Check(path);
  return camera;
}

void SaveCamera(const Camera& camera, const std::string& path) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  out << YAML::Key << "width" << YAML::Value << camera.width << YAML::Key << "height" << YAML::Value << camera.height;
  out << YAML::Key << "fx" << YAML::Value << camera.fx << YAML::Key << "fy" << YAML::Value << camera.fy;
  out << YAML::Key << "cx" << YAML::Value << camera.cx << YAML::Key << "cy" << YAML::Value << camera.cy;
  out << YAML::Key << "near" << YAML::Value << camera.near_mm << YAML::Key << "far" << YAML::Value << camera.far_mm;
  if (camera.HasDistortion()) {
      for (int i = 0; i < 5; ++i) out << YAML::Key << kDistortionKeys[i] << YAML::Value << camera.distortion[i];
  }
  if (!camera.mask_path.empty()) {
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    out << YAML::Key << "mask" << YAML::Value
        << std::filesystem::proximate(camera.mask_path, parent.empty() ? "." : parent).string();
  }
  out << YAML::EndMap;
  WriteFileAtomically(path, std::string(out.c_str()) + "\n");
}

}  // namespace ddvnb
