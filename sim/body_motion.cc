#include "sim/body_motion.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/SVD>

#include "core/error.h"

namespace ddvnb {

namespace {
// Enough plane waves that the static field looks random, few enough to evaluate per vertex cheaply.
constexpr int kStaticModes = 16;
}  // namespace

void BodyMotionOptions::Check(const std::string& context) const {
  CheckOption(std::isfinite(static_rms_mm) && static_rms_mm >= 0 && static_rms_mm <= 50, context, "static_rms_mm",
              "must be in [0, 50]", static_rms_mm);
  CheckOption(std::isfinite(static_wavelength_mm) && static_wavelength_mm >= 5 && static_wavelength_mm <= 1e4, context,
              "static_wavelength_mm", "must be in [5, 10000]", static_wavelength_mm);
  CheckOption(std::isfinite(breathing_mm) && breathing_mm >= 0 && breathing_mm <= 50, context, "breathing_mm",
              "must be in [0, 50]", breathing_mm);
  CheckOption(std::isfinite(breathing_trachea_mm) && breathing_trachea_mm >= 0 && breathing_trachea_mm <= 50, context,
              "breathing_trachea_mm", "must be in [0, 50]", breathing_trachea_mm);
  CheckOption(std::isfinite(breathing_period_s) && breathing_period_s >= 0.1 && breathing_period_s <= 1000, context,
              "breathing_period_s", "must be in [0.1, 1000]", breathing_period_s);
  CheckOption(std::isfinite(breathing_lateral) && breathing_lateral >= 0 && breathing_lateral <= 1, context,
              "breathing_lateral", "must be in [0, 1]", breathing_lateral);
}

const ConfigFields<BodyMotionOptions>& BodyMotionOptions::Fields() {
  static const ConfigFields<BodyMotionOptions> fields = {
      {"static_rms_mm", &BodyMotionOptions::static_rms_mm},
      {"static_wavelength_mm", &BodyMotionOptions::static_wavelength_mm},
      {"breathing_mm", &BodyMotionOptions::breathing_mm},
      {"breathing_trachea_mm", &BodyMotionOptions::breathing_trachea_mm},
      {"breathing_period_s", &BodyMotionOptions::breathing_period_s},
      {"breathing_lateral", &BodyMotionOptions::breathing_lateral}};
  return fields;
}

BodyMotionOptions ReadBodyMotionOptions(const ConfigReader& config, const std::string& section) {
  BodyMotionOptions o;
  if (!config.Has(section)) return o;
  GetFields(config.Section(section), BodyMotionOptions::Fields(), &o);
  o.Check(Cat(config.source(), " (", section, ")"));
  return o;
}

BodyMotion::BodyMotion(const TriangleMesh& model, const AirwayTree& tree, const BodyMotionOptions& options)
    : options_(options), model_(model) {
  options.Check("body motion");
  model.Check("body motion");
  if (tree.branches.empty()) throw Error("body motion: the airway has no centreline");
  entry_mm_ = tree.branches[0].start_mm;
  caudal_ = tree.branches[0].Direction();
  carina_depth_mm_ = (tree.branches[0].end_mm - entry_mm_).dot(caudal_);
  lowest_depth_mm_ = carina_depth_mm_;
  for (const Branch& branch : tree.branches)
    for (const CenterlinePoint& point : branch.AxisPoints())
      lowest_depth_mm_ = std::max(lowest_depth_mm_, (point.position_mm - entry_mm_).dot(caudal_));
  for (const Eigen::Vector3f& vertex : model.vertices) {
    const Eigen::Vector3d offset = vertex.cast<double>() - entry_mm_;
    widest_mm_ = std::max(widest_mm_, (offset - offset.dot(caudal_) * caudal_).norm());
  }

  if (options.Static()) {
    std::mt19937_64 rng(options.seed);
    std::normal_distribution<double> normal;
    std::uniform_real_distribution<double> uniform(0, 1);
    const double wave_number = 2 * M_PI / options.static_wavelength_mm;
    for (int k = 0; k < kStaticModes; ++k) {
      Mode mode;
      const Eigen::Vector3d direction = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
      mode.wave_vector = direction * wave_number * (0.75 + 0.5 * uniform(rng));
      mode.amplitude_mm = Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
      mode.phase = 2 * M_PI * uniform(rng);
      modes_.push_back(mode);
    }
    // Scaled so that its RMS over the airway's vertices is the one asked for.
    double sum_squares = 0;
    for (const Eigen::Vector3f& vertex : model.vertices) sum_squares += StaticAt(vertex.cast<double>()).squaredNorm();
    const double scale = options.static_rms_mm / std::sqrt(sum_squares / double(model.vertices.size()));
    for (Mode& mode : modes_) mode.amplitude_mm *= scale;
  }
  static_mm_.reserve(model.vertices.size());
  breathing_mm_.reserve(model.vertices.size());
  for (const Eigen::Vector3f& vertex : model.vertices) {
    static_mm_.push_back(StaticAt(vertex.cast<double>()).cast<float>());
    breathing_mm_.push_back(BreathingAt(vertex.cast<double>()).cast<float>());
  }
}

Eigen::Vector3d BodyMotion::StaticAt(const Eigen::Vector3d& model_point_mm) const {
  Eigen::Vector3d displacement = Eigen::Vector3d::Zero();
  for (const Mode& mode : modes_)
    displacement += mode.amplitude_mm * std::sin(mode.wave_vector.dot(model_point_mm) + mode.phase);
  return displacement;
}

Eigen::Vector3d BodyMotion::BreathingAt(const Eigen::Vector3d& model_point_mm) const {
  if (!options_.Breathing()) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d offset = model_point_mm - entry_mm_;
  const double depth = offset.dot(caudal_);
  // The diaphragm moves the bases most: from the trachea's amplitude at the carina to the full one at the lowest
  // point of the tree.
  const double span = lowest_depth_mm_ - carina_depth_mm_;
  const double ramp = span > 0 ? std::clamp((depth - carina_depth_mm_) / span, 0.0, 1.0) : 0.0;
  const double amplitude = options_.breathing_trachea_mm + (options_.breathing_mm - options_.breathing_trachea_mm) * ramp;
  const Eigen::Vector3d lateral = offset - depth * caudal_;
  const double expansion = widest_mm_ > 0 ? options_.breathing_lateral * amplitude / widest_mm_ : 0.0;
  return amplitude * caudal_ + expansion * lateral;
}

double BodyMotion::BreathingPhase(double t_s) const {
  return 0.5 * (1 - std::cos(2 * M_PI * t_s / options_.breathing_period_s));
}

Eigen::Vector3d BodyMotion::Displacement(const Eigen::Vector3d& model_point_mm, double t_s) const {
  return StaticAt(model_point_mm) + BreathingPhase(t_s) * BreathingAt(model_point_mm);
}

Eigen::Isometry3d BodyMotion::BodyPose(const Eigen::Isometry3d& world_from_cam, double t_s) const {
  const auto displacement = [&](const Eigen::Vector3d& point) { return Displacement(point, t_s); };
  Eigen::Isometry3d body = Eigen::Isometry3d::Identity();
  body.linear() = LocalRotation(displacement, world_from_cam.translation()) * world_from_cam.linear();
  body.translation() = world_from_cam.translation() + displacement(world_from_cam.translation());
  return body;
}

void BodyMotion::BodyVertices(double t_s, std::vector<Eigen::Vector3f>* vertices) const {
  const float phase = float(BreathingPhase(t_s));
  vertices->resize(model_.vertices.size());
  for (size_t i = 0; i < model_.vertices.size(); ++i)
    (*vertices)[i] = model_.vertices[i] + static_mm_[i] + phase * breathing_mm_[i];
}

TriangleMesh BodyMotion::BodyMesh(double t_s) const {
  TriangleMesh mesh;
  mesh.faces = model_.faces;
  BodyVertices(t_s, &mesh.vertices);
  return mesh;
}

Eigen::Matrix3d LocalRotation(const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& displacement,
                              const Eigen::Vector3d& point_mm, double step_mm) {
  Eigen::Matrix3d deformation_gradient = Eigen::Matrix3d::Identity();
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Vector3d step = Eigen::Vector3d::Unit(axis) * step_mm;
    deformation_gradient.col(axis) += (displacement(point_mm + step) - displacement(point_mm - step)) / (2 * step_mm);
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(deformation_gradient, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d rotation = svd.matrixU() * svd.matrixV().transpose();
  if (rotation.determinant() < 0) {  // a reflection: the nearest rotation flips the weakest direction
    Eigen::Matrix3d u = svd.matrixU();
    u.col(2) = -u.col(2);
    rotation = u * svd.matrixV().transpose();
  }
  return rotation;
}

}  // namespace ddvnb
