#include "core/camera.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <Eigen/LU>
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
  for (int i = 0; i < 5; ++i) {
    const char* key = lens == LensModel::kFisheye ? (i < 4 ? kFisheyeKeys[i] : "distortion[4]") : kDistortionKeys[i];
    CheckOption(std::isfinite(distortion[i]), context, key, "must be finite", distortion[i]);
  }
  CheckOption(lens != LensModel::kFisheye || distortion[4] == 0, context, "distortion", "of a fisheye has 4 coefficients",
              distortion[4]);
  for (const auto& [key, value] : {std::pair{"undistorted_fx", undistorted_fx}, std::pair{"undistorted_fy", undistorted_fy}}) {
    CheckOption(std::isfinite(value) && value >= 0, context, key, "must be > 0 (0: the lens's own)", value);
    CheckOption(value == 0 || HasDistortion(), context, key, "needs a lens (distortion_model fisheye, or radtan with coefficients)",
                value);
  }
}

Eigen::Vector2d Camera::Distort(const Eigen::Vector2d& ideal) const {
  const double* d = distortion.data();
  if (lens == LensModel::kFisheye) {
    const double r = ideal.norm();
    if (r < 1e-12) return ideal;
    const double theta = std::atan(r), t2 = theta * theta;
    const double theta_d = theta * (1 + t2 * (d[0] + t2 * (d[1] + t2 * (d[2] + t2 * d[3]))));
    return ideal * (theta_d / r);
  }
  const double x = ideal.x(), y = ideal.y(), r2 = x * x + y * y;
  const double radial = 1 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
  return {x * radial + 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x),
          y * radial + d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y};
}

Eigen::Vector2d Camera::Undistort(const Eigen::Vector2d& distorted) const {
  // Newton's method on Distort(p) = distorted, with a numeric Jacobian: both models are smooth and near the
  // identity where a lens is used, so a few steps from the distorted point itself converge.
  Eigen::Vector2d p = distorted;
  for (int iteration = 0; iteration < 20; ++iteration) {
    const Eigen::Vector2d residual = Distort(p) - distorted;
    if (residual.norm() < 1e-12) break;
    const double h = 1e-7 * std::max(1.0, p.norm());
    Eigen::Matrix2d jacobian;
    jacobian.col(0) = (Distort(p + Eigen::Vector2d(h, 0)) - Distort(p - Eigen::Vector2d(h, 0))) / (2 * h);
    jacobian.col(1) = (Distort(p + Eigen::Vector2d(0, h)) - Distort(p - Eigen::Vector2d(0, h))) / (2 * h);
    if (!(std::abs(jacobian.determinant()) > 1e-12)) break;  // the model's fold: nothing maps beyond it
    p -= jacobian.inverse() * residual;
  }
  return p;
}

Camera Camera::Undistorted() const {
  Camera out = *this;
  out.lens = LensModel::kRadialTangential;
  out.distortion = {};
  if (undistorted_fx > 0) out.fx = undistorted_fx;
  if (undistorted_fy > 0) out.fy = undistorted_fy;
  out.undistorted_fx = out.undistorted_fy = 0;
  return out;
}

Eigen::Matrix3d Camera::K() const {
  Eigen::Matrix3d k;
  k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return k;
}

bool Camera::HasDistortion() const {
  if (lens == LensModel::kFisheye) return true;  // equidistant even with no coefficients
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
  out.undistorted_fx = sx * undistorted_fx;
  out.undistorted_fy = sy * undistorted_fy;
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
  // DESIGN.md: none (no coefficients), radtan (the default where coefficients are given) or fisheye.
  const std::string model = reader.Get<std::string>("distortion_model", "radtan");
  CheckOption(model == "none" || model == "radtan" || model == "fisheye", path, "distortion_model",
              "must be none, radtan or fisheye", model);
  camera.lens = model == "fisheye" ? LensModel::kFisheye : LensModel::kRadialTangential;
  if (camera.lens == LensModel::kFisheye) {
    for (int i = 0; i < 4; ++i) camera.distortion[i] = reader.Get<double>(kFisheyeKeys[i], 0.0);
  } else if (model == "radtan") {
    for (int i = 0; i < 5; ++i) camera.distortion[i] = reader.Get<double>(kDistortionKeys[i], 0.0);
  }
  camera.undistorted_fx = reader.Get<double>("undistorted_fx", 0.0);
  camera.undistorted_fy = reader.Get<double>("undistorted_fy", 0.0);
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
  if (camera.lens == LensModel::kFisheye) {
    out << YAML::Key << "distortion_model" << YAML::Value << "fisheye";
    for (int i = 0; i < 4; ++i) out << YAML::Key << kFisheyeKeys[i] << YAML::Value << camera.distortion[i];
  } else if (camera.HasDistortion()) {
    for (int i = 0; i < 5; ++i) out << YAML::Key << kDistortionKeys[i] << YAML::Value << camera.distortion[i];
  }
  if (camera.undistorted_fx > 0) out << YAML::Key << "undistorted_fx" << YAML::Value << camera.undistorted_fx;
  if (camera.undistorted_fy > 0) out << YAML::Key << "undistorted_fy" << YAML::Value << camera.undistorted_fy;
  if (!camera.mask_path.empty()) {
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    out << YAML::Key << "mask" << YAML::Value
        << std::filesystem::proximate(camera.mask_path, parent.empty() ? "." : parent).string();
  }
  out << YAML::EndMap;
  WriteFileAtomically(path, std::string(out.c_str()) + "\n");
}

}  // namespace ddvnb
