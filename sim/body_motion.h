#pragma once
// CT-to-body mismatch: the airway at bronchoscopy is not the airway of the CT. A static smooth deformation
// (segmentation and lung-volume error) and breathing (periodic, growing from the trachea to the lower lobes,
// mostly cranio-caudal) move every point of the model; the scope moves with the tissue around it. The simulator
// renders frames from the body's airway while the tracker keeps the model: where on the CT the scope is stays the
// truth it is scored against.
//
// The displacement is a function of the model point and the time (Lagrangian): body = model + static(x) +
// phase(t) breathing(x), phase(t) = (1 - cos(2 pi t / period)) / 2 in [0, 1] (exhaled at t = 0).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/config.h"
#include "sim/airway_tree.h"
#include "sim/triangle_mesh.h"

namespace ddvnb {

struct BodyMotionOptions {
  double static_rms_mm = 0;          // RMS of the static deformation over the airway's vertices (0: none)
  double static_wavelength_mm = 60;  // its typical wavelength
  double breathing_mm = 0;           // peak breathing displacement at the lowest point of the tree (0: none)
  double breathing_trachea_mm = 1;   // ... and in the trachea (with breathing on)
  double breathing_period_s = 4;
  // The lungs' lateral expansion: at the widest point of the tree, this fraction of the local cranio-caudal
  // amplitude, away from the trachea's axis.
  double breathing_lateral = 0.3;
  uint64_t seed = 0;  // draws the static deformation

  // The numeric fields as the `mismatch:` section names them (seed is not one: a dataset draws it per case).
  static const ConfigFields<BodyMotionOptions>& Fields();
  bool Static() const { return static_rms_mm > 0; }
  bool Breathing() const { return breathing_mm > 0; }
  bool Active() const { return Static() || Breathing(); }
  // Error("<context>: <field> ...") for a negative, non-finite or out-of-range value.
  void Check(const std::string& context) const;
};

// The `section` of a sim config (`mismatch:`; every key of Fields() optional).
BodyMotionOptions ReadBodyMotionOptions(const ConfigReader& config, const std::string& section);

class BodyMotion {
 public:
  // The cranio-caudal axis is the trachea's direction (branch 0, entry to carina); breathing's amplitude grows
  // linearly from the carina to the tree's lowest point along it.
  BodyMotion(const TriangleMesh& model, const AirwayTree& tree, const BodyMotionOptions& options);

  const BodyMotionOptions& options() const { return options_; }
  const TriangleMesh& model() const { return model_; }

  // body point - model point, at time t (s).
  Eigen::Vector3d Displacement(const Eigen::Vector3d& model_point_mm, double t_s) const;
  // The scope carried by the tissue: its centre displaced, its axes turned by the deformation's local rotation.
  Eigen::Isometry3d BodyPose(const Eigen::Isometry3d& world_from_cam, double t_s) const;
  // The airway's vertices in the body at time t (the model's faces index them).
  void BodyVertices(double t_s, std::vector<Eigen::Vector3f>* vertices) const;
  TriangleMesh BodyMesh(double t_s) const;

  // Breathing's phase in [0, 1] at time t.
  double BreathingPhase(double t_s) const;
  // The peak (phase 1) breathing displacement at a model point.
  Eigen::Vector3d BreathingAt(const Eigen::Vector3d& model_point_mm) const;
  Eigen::Vector3d StaticAt(const Eigen::Vector3d& model_point_mm) const;

 private:
  struct Mode {
    Eigen::Vector3d wave_vector, amplitude_mm;
    double phase = 0;
  };
  BodyMotionOptions options_;
  TriangleMesh model_;
  std::vector<Mode> modes_;
  Eigen::Vector3d entry_mm_, caudal_;  // trachea entry and the cranio-caudal axis (towards the feet)
  double carina_depth_mm_ = 0, lowest_depth_mm_ = 0, widest_mm_ = 0;
  // Per vertex: the static displacement and the peak breathing displacement.
  std::vector<Eigen::Vector3f> static_mm_, breathing_mm_;
};

// The rotation part (polar decomposition) of x -> x + displacement(x) at `point`, from its central-difference
// Jacobian with step `step_mm`.
Eigen::Matrix3d LocalRotation(const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& displacement,
                              const Eigen::Vector3d& point_mm, double step_mm = 0.5);

}  // namespace ddvnb
