#include "core/depth_metrics.h"

#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "tests/test_util.h"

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

// SSIM's windows hold only valid neighbours: an estimate equal to the truth wherever the truth is valid and inside
// the mask scores 1, whatever it holds elsewhere. Before, a window by an invalid pixel took in its 0 (and the
// estimate's value there) and the same estimate scored below 1.
TEST(DepthMetrics, SsimWindowsHoldOnlyValidPixels) {
  cv::Mat1f gt = Ramp(32, 32, 10), est = gt.clone();
  gt(cv::Rect(12, 12, 6, 6)).setTo(0);   // no truth: a miss, or the far lumen past the range
  est(cv::Rect(12, 12, 6, 6)).setTo(120);
  cv::Mat1b mask(32, 32, uchar(1));
  mask(cv::Rect(0, 0, 32, 5)).setTo(0);  // outside the scope's image
  est(cv::Rect(0, 0, 32, 5)).setTo(3);
  EXPECT_NEAR(EvaluateDepthFrame(gt, est, 150, mask).ssim, 1, 1e-6);
  // A real difference inside still shows.
  cv::Mat1f wrong = est.clone();
  wrong(cv::Rect(20, 20, 8, 8)) += 25;
  EXPECT_LT(EvaluateDepthFrame(gt, wrong, 150, mask).ssim, 0.99);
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
  // A mask of another size is refused, not read past its end.
  EXPECT_THROW(MaskedNcc(a, b, cv::Mat1b(2, 2, uchar(255)), 4), Error);
}

TEST(DepthMetrics, ErrorByTrueDepthRange) {
  // Truth 10..101 mm; the estimate is 1 mm deep below 40 mm and half the truth from 40 mm on.
  const cv::Mat1f gt = Ramp(4, 46, 10);  // 10 + u + 2 v
  cv::Mat1f est = gt.clone();
  for (float& z : est) z = z < 40 ? z + 1 : z / 2;
  const DepthFrameMetrics m = EvaluateDepthFrame(gt, est, 150, cv::Mat1b(), {0, 10, 40, 150});
  ASSERT_EQ(m.ranges.size(), 3u);
  EXPECT_EQ(m.ranges[0].pixels, 0);
  EXPECT_TRUE(std::isnan(m.ranges[0].MeanRatio()));  // an empty range has no mean, not a zero one
  // A naive count and mean of the far half, against the breakdown.
  long near = 0, far = 0;
  double far_sum = 0, near_ratio = 0;
  for (float z : gt) {
    if (z < 40) ++near, near_ratio += (z + 1) / z;
    else ++far, far_sum += z;
  }
  EXPECT_EQ(m.ranges[1].pixels, near);
  EXPECT_EQ(m.ranges[2].pixels, far);
  EXPECT_EQ(near + far, m.valid_pixels);
  EXPECT_NEAR(m.ranges[1].MeanErrorMm(), 1, 1e-5);
  EXPECT_NEAR(m.ranges[1].MeanRatio(), near_ratio / near, 1e-6);
  EXPECT_NEAR(m.ranges[2].MeanRatio(), 0.5, 1e-6);
  EXPECT_NEAR(m.ranges[2].MeanErrorMm(), -far_sum / far / 2, 1e-4);
  EXPECT_NEAR(m.ranges[2].MeanAbsErrorMm(), far_sum / far / 2, 1e-4);
  // Truth at z_max (clamped) falls in the last range, which includes its upper edge.
  cv::Mat1f deep(2, 2, 400.0f);
  EXPECT_EQ(EvaluateDepthFrame(deep, deep, 150, cv::Mat1b(), {0, 80, 150}).ranges[1].pixels, 4);
  EXPECT_THROW(EvaluateDepthFrame(gt, est, 150, cv::Mat1b(), {0, 40, 40}), Error);
  EXPECT_THROW(EvaluateDepthFrame(gt, est, 150, cv::Mat1b(), {10}), Error);
  EXPECT_TRUE(EvaluateDepthFrame(gt, est, 150).ranges.empty());
}

TEST(DepthMetrics, RangesSumOverFramesByPixel) {
  const std::vector<double> edges = DefaultDepthRangeEdges(150);
  EXPECT_EQ(edges, (std::vector<double>{0, 10, 20, 40, 80, 150}));
  EXPECT_EQ(DefaultDepthRangeEdges(30), (std::vector<double>{0, 10, 20, 30}));
  // Frame a: 4 pixels 2 mm deep at 50 mm; frame b: 12 pixels 2 mm shallow at 60 mm. Pixel-weighted mean: -1.
  const cv::Mat1f a(2, 2, 50.0f), b(3, 4, 60.0f);
  const DepthMetrics s = SummarizeDepth({EvaluateDepthFrame(a, a + 2, 150, cv::Mat1b(), edges),
                                         EvaluateDepthFrame(b, b - 2, 150, cv::Mat1b(), edges)});
  ASSERT_EQ(s.ranges.size(), 5u);
  EXPECT_EQ(s.ranges[3].pixels, 16);
  EXPECT_NEAR(s.ranges[3].MeanErrorMm(), (4 * 2.0 - 12 * 2.0) / 16, 1e-6);
  EXPECT_NEAR(s.ranges[3].MeanAbsErrorMm(), 2, 1e-6);
  EXPECT_THROW(SummarizeDepth({EvaluateDepthFrame(a, a, 150, cv::Mat1b(), edges), EvaluateDepthFrame(a, a, 150)}),
               Error);
  // A range no pixel falls in has no error (NaN; n/a and null), not a zero one.
  EXPECT_EQ(s.ranges[0].pixels, 0);
  EXPECT_TRUE(std::isnan(s.ranges[0].MeanErrorMm()));
  EXPECT_TRUE(std::isnan(s.ranges[0].MeanRatio()));
  EXPECT_NE(s.Table().find("  0.0 -   10.0     0                      n/a"), std::string::npos) << s.Table();
  // The report lists every range, the empty one with null figures.
  const nlohmann::json report = nlohmann::json::parse(s.Json());
  ASSERT_EQ(report["by_true_depth"].size(), 5u) << s.Json();
  const nlohmann::json& empty = report["by_true_depth"][0];
  EXPECT_EQ(empty["pixels"].get<int>(), 0);
  for (const char* key : {"mean_error_mm", "mean_abs_error_mm", "est_over_true"}) EXPECT_TRUE(empty[key].is_null()) << key;
  EXPECT_EQ(report["by_true_depth"][3]["pixels"].get<int>(), 16);
  EXPECT_NEAR(report["by_true_depth"][3]["mean_abs_error_mm"].get<double>(), 2, 1e-6);
  EXPECT_EQ(report["by_true_depth"][3]["to_mm"].get<double>(), s.ranges[3].to_mm);
  EXPECT_EQ(report["rmse_mm"].get<double>(), s.rmse_mean_mm);
  EXPECT_NE(s.Table().find("est / true"), std::string::npos);
}

TEST(DepthMetrics, FramesWithoutTruthAreLeftOutOfTheMeansNotCountedAsPerfect) {
  const cv::Mat1f gt(4, 4, 20.0f), none(4, 4, 0.0f);
  const DepthFrameMetrics off = EvaluateDepthFrame(gt, gt + 3, 150), blank = EvaluateDepthFrame(none, gt, 150);
  EXPECT_EQ(blank.valid_pixels, 0);
  const DepthMetrics s = SummarizeDepth({off, blank, off});
  EXPECT_EQ(s.frames, 2);
  EXPECT_EQ(s.frames_without_truth, 1);
  EXPECT_NEAR(s.mae_mean_mm, 3, 1e-6);  // not (3 + 0 + 3) / 3
  EXPECT_NEAR(s.rmse_mean_mm, 3, 1e-6);
  EXPECT_NEAR(s.scale_drift_mean, -0.15, 1e-6);
  EXPECT_EQ(s.per_frame.size(), 3u);
  EXPECT_NE(s.Table().find("frames        2  (and 1 without valid true depth, left out)"), std::string::npos)
      << s.Table();
  EXPECT_EQ(nlohmann::json::parse(s.Json())["frames_without_truth"].get<int>(), 1) << s.Json();
  EXPECT_ERROR_MENTIONS(SummarizeDepth({blank, blank}), "none of the 2 frames", "valid true depth");
  EXPECT_EQ(SummarizeDepth({}).frames, 0);
}

}  // namespace
}  // namespace ddvnb
