#pragma once
// Depth metrics of DESIGN.md, per frame over pixels where the ground truth is valid (and inside the mask), the
// ground truth clamped to z_max as the network's output is: MAE, RMSE (mm), NCC, SSIM (on depth / z_max) and
// scale drift 1 - mean(z_est) / mean(z_gt). Also the masked NCC registration maximises.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace ddvnb {

struct DepthFrameMetrics {
  double mae_mm = 0, rmse_mm = 0, ncc = 0, ssim = 0, scale_drift = 0;
  int valid_pixels = 0;
};

struct DepthMetrics {
  int frames = 0;
  double mae_mean_mm = 0, mae_std_mm = 0, rmse_mean_mm = 0, rmse_std_mm = 0;
  double ncc_mean = 0, ssim_mean = 0, scale_drift_mean = 0, scale_drift_std = 0;
  std::vector<DepthFrameMetrics> per_frame;
  std::string Table() const;
  std::string Json() const;
};

// `mask` empty = every pixel. Throws when sizes differ.
DepthFrameMetrics EvaluateDepthFrame(const cv::Mat1f& gt_mm, const cv::Mat1f& est_mm, double z_max_mm,
                                     const cv::Mat1b& mask = cv::Mat1b());
DepthMetrics SummarizeDepth(const std::vector<DepthFrameMetrics>& frames);

// Normalised cross-correlation over pixels where both maps are valid (> 0) and `mask` (if given) is set;
// 0 when fewer than `min_pixels` qualify or either map is constant there.
double MaskedNcc(const cv::Mat1f& a, const cv::Mat1f& b, const cv::Mat1b& mask = cv::Mat1b(), int min_pixels = 16);

}  // namespace ddvnb
