#pragma once
// Depth metrics of DESIGN.md, per frame over pixels where the ground truth is valid (and inside the mask), the
// ground truth clamped to z_max as the network's output is: MAE, RMSE (mm), NCC, SSIM (on depth / z_max) and
// scale drift 1 - mean(z_est) / mean(z_gt); optionally the error by range of true depth (a net's error is rarely
// even: one that cannot see down the dark lumen compresses the far depths, which a frame's RMSE hides and
// registration does not forgive). Also the masked NCC registration maximises.
#include <limits>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace ddvnb {

// Sums over the pixels whose (clamped) true depth lies in [from_mm, to_mm); the last range includes to_mm.
struct DepthRangeError {
  double from_mm = 0, to_mm = 0;
  long pixels = 0;
  double error_sum_mm = 0, abs_error_sum_mm = 0, ratio_sum = 0;  // of est - gt, |est - gt|, est / gt
  // NaN for a range without pixels: no error there is not a zero error.
  double MeanErrorMm() const { return MeanOf(error_sum_mm); }
  double MeanAbsErrorMm() const { return MeanOf(abs_error_sum_mm); }
  double MeanRatio() const { return MeanOf(ratio_sum); }

 private:
  double MeanOf(double sum) const { return pixels ? sum / pixels : std::numeric_limits<double>::quiet_NaN(); }
};

struct DepthFrameMetrics {
  double mae_mm = 0, rmse_mm = 0, ncc = 0, ssim = 0, scale_drift = 0;
  int valid_pixels = 0;
  std::vector<DepthRangeError> ranges;  // one per interval of the edges asked for
};

struct DepthMetrics {
  int frames = 0;                // with valid true depth: the means are over these
  int frames_without_truth = 0;  // left out of the means (they would pull them towards 0)
  double mae_mean_mm = 0, mae_std_mm = 0, rmse_mean_mm = 0, rmse_std_mm = 0;
  double ncc_mean = 0, ssim_mean = 0, scale_drift_mean = 0, scale_drift_std = 0;
  std::vector<DepthFrameMetrics> per_frame;
  std::vector<DepthRangeError> ranges;  // summed over every frame's pixels, not averaged over frames
  std::string Table() const;
  std::string Json() const;
};

// `mask` empty = every pixel. `range_edges_mm`: increasing edges of the true-depth ranges to break the error down
// by (empty = none), e.g. DefaultDepthRangeEdges. Throws when sizes differ or the edges do not increase.
DepthFrameMetrics EvaluateDepthFrame(const cv::Mat1f& gt_mm, const cv::Mat1f& est_mm, double z_max_mm,
                                     const cv::Mat1b& mask = cv::Mat1b(),
                                     const std::vector<double>& range_edges_mm = {});
// Throws when the frames were broken down by different ranges, or when frames were given and none has valid truth.
DepthMetrics SummarizeDepth(const std::vector<DepthFrameMetrics>& frames);

// 0, 10, 20, 40, 80 mm and z_max (those below z_max): wall, near lumen, mid lumen, far lumen.
std::vector<double> DefaultDepthRangeEdges(double z_max_mm);

// Normalised cross-correlation over pixels where both maps are valid (> 0) and `mask` (if given) is set;
// 0 when fewer than `min_pixels` qualify or either map is constant there.
double MaskedNcc(const cv::Mat1f& a, const cv::Mat1f& b, const cv::Mat1b& mask = cv::Mat1b(), int min_pixels = 16);

}  // namespace ddvnb
