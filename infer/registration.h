#pragma once
// Depth-map registration against the airway model (paper eq. 9): maximise NCC(z_est, render(P)) over the 6 DoF
// of P near an initial guess, with a derivative-free optimiser inside a
// bounded search box (Nelder-Mead with restarts by default: on generated airways it was the most accurate of
// NLopt's derivative-free methods, see docs/performance.md), at a registration resolution lower than the network's, the rendered depth clamped to z_max
// as the network's estimate is, and the scope's mask respected.
#include <string>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "core/camera.h"
#include "sim/depth_renderer.h"

namespace ddvnb {

class ConfigReader;

struct RegistrationOptions {
  int size = 64;                       // registration resolution (square), pixels
  double z_max_mm = 150;               // both maps are clamped to this; "no surface" counts as z_max
  double max_translation_mm = 10.0;    // half-size of the search box around the initial guess
  double max_rotation_deg = 20.0;
  double tolerance = 0.01;             // the paper's Powell tolerance, on the box-normalised parameters
  int max_evaluations = 800;
  double min_ncc = 0.9;                // below this a registration is reported as failed
  // NCC is blind to a depth offset, and a step along the airway's axis mostly is one; DD-VNB's depth is
  // scale-aware, so the mean absolute difference (relative to z_max) joins the cost with this weight (0 = NCC only).
  double absolute_weight = 0.0;
  std::string algorithm = "neldermead";  // neldermead, bobyqa or praxis (NLopt); chosen by measurement
  // What the NCC compares, of the clamped maps: depth (the paper) or log_depth. A depth net's error grows with
  // depth (its far range is compressed); the log weighs the near wall, where it is right, as much as the lumen,
  // but says less of the position along the airway: for a loop whose flow carries that (docs/tuning.md).
  std::string compared = "depth";
  // Threads one registration's renders are shared out over. Beside the tracker's ego-motion loop 2 still pays on
  // 2 cores: the helper takes the core whenever the loop waits (measured, docs/performance.md).
  int threads = 1;
  void Check(const std::string& context = "registration") const;
};

RegistrationOptions ReadRegistrationOptions(const ConfigReader& section);

struct RegistrationSummary {
  Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();
  double ncc = 0, initial_ncc = 0;
  int evaluations = 0;
  double seconds = 0;
  bool converged = false;   // the optimiser met its tolerance (not its evaluation limit), off the box's faces,
                            // with ncc >= min_ncc
  bool at_bound = false;    // the optimum lies on the search box: the true pose may be outside it
  std::string BriefReport() const;
};

// Prepares an estimated depth map (any size, camera `camera`) for registration: clamped to z_max (0 -> z_max),
// resized to options.size. The returned camera is the matching one.
cv::Mat1f PrepareRegistrationDepth(const cv::Mat1f& depth_mm, const Camera& camera, const RegistrationOptions& options,
                                   Camera* registration_camera);

// `estimate` and `camera` at the registration resolution (see PrepareRegistrationDepth); `mask` optional, same size.
RegistrationSummary Register(const cv::Mat1f& estimate, const Camera& camera,
                             const Eigen::Isometry3d& initial_world_from_cam, const DepthRenderer& renderer,
                             const RegistrationOptions& options, const cv::Mat1b& mask = cv::Mat1b());

// Depth as registration compares it: clamped to z_max, with "no surface" (0) counted as z_max.
cv::Mat1f ClampDepth(const cv::Mat1f& depth_mm, double z_max_mm);

// A clamped depth map as registration's NCC compares it (options.compared).
cv::Mat1f ComparedMap(const cv::Mat1f& clamped_depth_mm, const std::string& compared);

// One evaluation's comparison of a render with the estimate, as ClampDepth, ComparedMap and MaskedNcc make it
// (the render clamped, mapped, its NCC with the estimate) and, where the cost weighs it (absolute_weight > 0),
// the mean absolute difference: in place, in a buffer kept from one evaluation to the next, with no map
// allocated. `target` is the clamped estimate, `compared_target` its ComparedMap; their pixels, and the mask's,
// are shared, not copied.
class RenderComparison {
 public:
  RenderComparison(const cv::Mat1f& target, const cv::Mat1f& compared_target, const RegistrationOptions& options,
                   const cv::Mat1b& mask);
  // Where the next render goes (DepthRenderer::RenderDepthInto); Ncc overwrites it.
  cv::Mat1f& rendered() { return rendered_; }
  // Of rendered(); `mean_difference`: the mean |target - clamped render| / z_max over the mask (0 when not weighed).
  double Ncc(double* mean_difference);

 private:
  cv::Mat1f target_, compared_target_;  // continuous, as the loops read them
  cv::Mat1b mask_;
  const float z_max_;
  const bool log_, absolute_;
  cv::Mat1f rendered_;
};

// NCC between `estimate` and the model rendered at `world_from_cam`, both clamped as registration does, of the
// depth itself (registration's `compared: depth`).
double RenderedNcc(const cv::Mat1f& estimate, const Camera& camera, const Eigen::Isometry3d& world_from_cam,
                   const DepthRenderer& renderer, double z_max_mm, const cv::Mat1b& mask = cv::Mat1b());

// How sharply the match at `world_from_cam` falls off along the camera's optical axis: its NCC, as registration
// compares the maps (options.compared), less the better of the NCCs `step_mm` ahead and `step_mm` behind. Near 0 in
// a straight tube, where depth does not tell the position along the axis; larger where a carina or a bend does.
// `estimate` and `camera` as Register takes them.
double AxialSharpness(const cv::Mat1f& estimate, const Camera& camera, const Eigen::Isometry3d& world_from_cam,
                      const DepthRenderer& renderer, const RegistrationOptions& options, double step_mm,
                      const cv::Mat1b& mask = cv::Mat1b());

}  // namespace ddvnb
