#pragma once
// Realistic bronchoscopy frames (the "real" domain X) from a rendered surface: a light travelling with the
// camera (inverse-square falloff), diffuse plus wet specular reflection, a procedural mucosa texture fixed on
// the surface in world coordinates (stable from frame to frame), vessels, cartilage rings in the trachea and
// main bronchi, per-frame auto-gain, vignetting, sensor noise and optional blur.
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/camera.h"
#include "sim/airway_tree.h"
#include "sim/depth_renderer.h"

namespace ddvnb {

// One patient's (or phantom's) appearance, drawn from a style and a case seed.
struct Material {
  cv::Vec3f mucosa_rgb, vessel_rgb, ring_rgb;  // linear RGB in [0, 1]
  double mottling = 0.2;          // relative albedo variation
  double mottling_scale_mm = 3;   // feature size of the mottling
  double vessel_density = 1;      // 0 = none
  double vessel_scale_mm = 6;
  double vessel_width = 0.06;     // fraction of the noise range that is vessel
  double ring_contrast = 0.3;     // 0 = no rings
  double ring_pitch_mm = 4;
  double specular = 0.4, shininess = 20;
  double ambient = 0.03;          // inter-reflected light, orientation-free, falling off with distance
  double vignetting = 0.35;       // brightness loss at the image corner
  double noise_sigma = 0.01;      // additive sensor noise, fraction of full scale
  double blur_sigma_px = 0;       // at 256 px; scaled with the image
  uint64_t texture_seed = 0;
};

// "phantom" (silicone: pale, glossy, no vessels) or "patient" (red mucosa, vessels, rings); Error otherwise.
Material DrawMaterial(const std::string& style, uint64_t case_seed);

// A straight airway segment whose front and side walls carry cartilage rings (the posterior wall does not).
struct RingedSegment {
  Eigen::Vector3d start_mm, end_mm;
  double radius_mm = 0;
  Eigen::Vector3d posterior = Eigen::Vector3d::UnitY();
};
// The trachea and main bronchi of a tree, their ringless back towards PosteriorAxis.
std::vector<RingedSegment> RingedSegments(const AirwayTree& tree);

// 8-bit BGR frame (OpenCV order). `frame_seed` drives only the sensor noise.
cv::Mat3b ShadeFrame(const SurfaceView& surface, const Camera& camera, const Eigen::Isometry3d& world_from_cam,
                     const Material& material, const std::vector<RingedSegment>& rings, uint64_t frame_seed);

// Smooth 3-D value noise in [-1, 1], deterministic in (point, seed).
double ValueNoise(const Eigen::Vector3d& point, uint64_t seed);

}  // namespace ddvnb
