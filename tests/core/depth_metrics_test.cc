#include "core/depth_metrics.h"

#include <gtest/gtest.h>

namespace ddvnb {
namespace {

cv::Mat1f Ramp(int rows, int cols, float offset) {
  cv::Mat1f m(rows, cols);
  for (int v = 0; v < rows; ++v)
    for (int u = 0; u < cols; ++u) m(v, u) = offset + u + 2.0f * v;
  return m;
}

TEST(DepthMetrics, ClosedForms) {
  const cv::Mat1f gt = Ramp(32, 32, 10);
  const DepthFrameMetrics same = EvaluateDepthFrame(gt, gt, 150);
  EXPECT_NEAR(same.mae_mm, 0, 1e-9);
  EXPECT_NEAR(same.ncc, 1, 1e-9);
  EXPECT_NEAR(same.ssim, 1, 1e-6);
  EXPECT_NEAR(same.scale_drift, 0, 1e-9);
  // A constant 2 mm offset: MAE = RMSE = 2, NCC still 1 (offset-blind), scale drift = -2 / mean(gt).
  const DepthFrameMetrics offset = EvaluateDepthFrame(gt, gt + 2, 150);
  EXPECT_NEAR(offset.mae_mm, 2, 1e-5);
  EXPECT_NEAR(offset.rmse_mm, 2, 1e-5);
  EXPECT_NEAR(offset.ncc, 1, 1e-6);
  EXPECT_NEAR(offset.scale_drift, -2 / cv::mean(gt)[0], 1e-6);
  // Half scale: drift 0.5.
  EXPECT_NEAR(EvaluateDepthFrame(gt, gt * 0.5, 150).scale_drift, 0.5, 1e-6);
}

TEST(DepthMetrics, InvalidTruthAndClampingAndMask) {
  cv::Mat1f gt = Ramp(8, 8, 10), est = gt.clone();
  gt(0, 0) = 0;
  est(0, 0) = 500;  // ignored: no truth there
  gt(1, 1) = 400;   // truth beyond z_max is clamped, as the net's output is
  est(1, 1) = 150;
  EXPECT_NEAR(EvaluateDepthFrame(gt, est, 150).mae_mm, 0, 1e-6);
  EXPECT_EQ(EvaluateDepthFrame(gt, est, 150).valid_pixels, 63);
  cv::Mat1b mask(8, 8, uchar(0));
  mask(cv::Rect(0, 0, 4, 4)).setTo(1);
  EXPECT_EQ(EvaluateDepthFrame(gt, est, 150, mask).valid_pixels, 15);
}

TEST(DepthMetrics, MaskedNccAgainstTheFormula) {
  const cv::Mat1f a = Ramp(4, 4, 1);
  cv::Mat1f b(4, 4);
  for (int i = 0; i < 16; ++i) b(i / 4, i % 4) = float((i * 7) % 5 + 1);
  // Naive NCC.
  double ma = cv::mean(a)[0], mb = cv::mean(b)[0], cov = 0, va = 0, vb = 0;
  for (int i = 0; i < 16; ++i) {
    const double x = a(i / 4, i % 4) - ma, y = b(i / 4, i % 4) - mb;
    cov += x * y;
    va += x * x;
    vb += y * y;
  }
  EXPECT_NEAR(MaskedNcc(a, b, cv::Mat1b(), 4), cov / std::sqrt(va * vb), 1e-9);
  EXPECT_EQ(MaskedNcc(a, cv::Mat1f(4, 4, 3.0f), cv::Mat1b(), 4), 0.0);  // constant: no correlation defined
}

}  // namespace
}  // namespace ddvnb
