#include "core/depth_metrics.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/json_text.h"

namespace ddvnb {

double MaskedNcc(const cv::Mat1f& a, const cv::Mat1f& b, const cv::Mat1b& mask, int min_pixels) {
  if (a.size() != b.size()) throw Error(Cat("ncc: sizes differ (", a.cols, "x", a.rows, " vs ", b.cols, "x", b.rows, ")"));
  if (!mask.empty() && mask.size() != a.size())
    throw Error(Cat("ncc: the mask is ", mask.cols, "x", mask.rows, ", the maps ", a.cols, "x", a.rows));
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  int n = 0;
  for (int v = 0; v < a.rows; ++v) {
    const float* pa = a[v];
    const float* pb = b[v];
    const uchar* pm = mask.empty() ? nullptr : mask[v];
    for (int u = 0; u < a.cols; ++u) {
      if (pa[u] <= 0 || pb[u] <= 0 || (pm && !pm[u])) continue;
      sa += pa[u];
      sb += pb[u];
      saa += double(pa[u]) * pa[u];
      sbb += double(pb[u]) * pb[u];
      sab += double(pa[u]) * pb[u];
      ++n;
    }
  }
  if (n < min_pixels) return 0;
  const double cov = sab - sa * sb / n, va = saa - sa * sa / n, vb = sbb - sb * sb / n;
  if (va <= 1e-12 || vb <= 1e-12) return 0;
  return cov / std::sqrt(va * vb);
}

namespace {
// SSIM (Wang et al. 2004) with an 11x11 Gaussian window on images in [0, 1], averaged over the weight mask. The
// window's statistics are of the valid pixels only (normalised convolution: each sum divided by the window's
// valid weight), so an invalid or masked-out neighbour, whatever it holds, counts for nothing.
double Ssim(const cv::Mat1f& x, const cv::Mat1f& y, const cv::Mat1f& weight) {
  constexpr double c1 = 0.01 * 0.01, c2 = 0.03 * 0.03;
  const auto blur = [](const cv::Mat& m) {
    cv::Mat out;
    cv::GaussianBlur(m, out, cv::Size(11, 11), 1.5);
    return out;
  };
  const cv::Mat1f valid = cv::max(blur(weight), 1e-12);
  const auto mean = [&](const cv::Mat& m) {
    cv::Mat out;
    cv::divide(blur(m.mul(weight)), valid, out);
    return out;
  };
  const cv::Mat mx = mean(x), my = mean(y);
  const cv::Mat sxx = mean(x.mul(x)) - mx.mul(mx), syy = mean(y.mul(y)) - my.mul(my), sxy = mean(x.mul(y)) - mx.mul(my);
  cv::Mat num = (2 * mx.mul(my) + c1).mul(2 * sxy + c2);
  cv::Mat den = (mx.mul(mx) + my.mul(my) + c1).mul(sxx + syy + c2);
  cv::Mat1f map;
  cv::divide(num, den, map);
  const double total = cv::sum(weight)[0];
  return total > 0 ? cv::sum(map.mul(weight))[0] / total : 0.0;
}
}  // namespace

std::vector<double> DefaultDepthRangeEdges(double z_max_mm) {
  std::vector<double> edges;
  for (double edge : {0.0, 10.0, 20.0, 40.0, 80.0})
    if (edge < z_max_mm) edges.push_back(edge);
  edges.push_back(z_max_mm);
  return edges;
}

DepthFrameMetrics EvaluateDepthFrame(const cv::Mat1f& gt_mm, const cv::Mat1f& est_mm, double z_max_mm,
                                     const cv::Mat1b& mask, const std::vector<double>& range_edges_mm) {
  if (gt_mm.size() != est_mm.size())
    throw Error(Cat("depth-eval: sizes differ (gt ", gt_mm.cols, "x", gt_mm.rows, ", estimate ", est_mm.cols, "x",
                    est_mm.rows, ")"));
  if (!mask.empty() && mask.size() != gt_mm.size()) throw Error("depth-eval: mask size differs from the depth maps");
  if (range_edges_mm.size() == 1) throw Error("depth-eval: depth ranges need at least two edges");
  DepthFrameMetrics m;
  for (size_t k = 0; k + 1 < range_edges_mm.size(); ++k) {
    if (!(range_edges_mm[k] < range_edges_mm[k + 1]))
      throw Error(Cat("depth-eval: depth range edges must increase (", range_edges_mm[k], " then ",
                      range_edges_mm[k + 1], ")"));
    m.ranges.emplace_back();
    m.ranges.back().from_mm = range_edges_mm[k];
    m.ranges.back().to_mm = range_edges_mm[k + 1];
  }
  const auto range_of = [&](double z) -> DepthRangeError* {
    if (m.ranges.empty() || z < m.ranges.front().from_mm || z > m.ranges.back().to_mm) return nullptr;
    const auto after = std::upper_bound(range_edges_mm.begin(), range_edges_mm.end(), z);
    const size_t k = std::min<size_t>(after - range_edges_mm.begin() - 1, m.ranges.size() - 1);
    return &m.ranges[k];
  };
  cv::Mat1f gt = cv::min(gt_mm, float(z_max_mm)), est = cv::min(cv::max(est_mm, 0.0f), float(z_max_mm));
  cv::Mat1f weight(gt.size(), 0.0f);
  double abs_sum = 0, sq_sum = 0, gt_sum = 0, est_sum = 0;
  for (int v = 0; v < gt.rows; ++v)
    for (int u = 0; u < gt.cols; ++u) {
      if (gt(v, u) <= 0 || (!mask.empty() && !mask(v, u))) continue;
      weight(v, u) = 1;
      const double d = est(v, u) - gt(v, u);
      abs_sum += std::abs(d);
      sq_sum += d * d;
      gt_sum += gt(v, u);
      est_sum += est(v, u);
      ++m.valid_pixels;
      if (DepthRangeError* range = range_of(gt(v, u))) {
        ++range->pixels;
        range->error_sum_mm += d;
        range->abs_error_sum_mm += std::abs(d);
        range->ratio_sum += est(v, u) / gt(v, u);
      }
    }
  if (m.valid_pixels == 0) return m;
  m.mae_mm = abs_sum / m.valid_pixels;
  m.rmse_mm = std::sqrt(sq_sum / m.valid_pixels);
  m.scale_drift = 1 - est_sum / gt_sum;
  // NCC over the valid ground truth (the estimate may be 0 there: count it as 0 depth, not as invalid).
  cv::Mat1f est_plus = est + 1e-3f;
  m.ncc = MaskedNcc(gt, est_plus, cv::Mat1b(weight > 0));
  m.ssim = Ssim(gt / z_max_mm, est / z_max_mm, weight);
  return m;
}

DepthMetrics SummarizeDepth(const std::vector<DepthFrameMetrics>& frames) {
  DepthMetrics s;
  s.per_frame = frames;
  if (frames.empty()) return s;
  std::vector<DepthFrameMetrics> measured;
  for (const DepthFrameMetrics& f : frames)
    if (f.valid_pixels > 0) measured.push_back(f);
  if (measured.empty())
    throw Error(Cat("depth-eval: none of the ", frames.size(), " frames has valid true depth (> 0)"));
  s.frames = static_cast<int>(measured.size());
  s.frames_without_truth = static_cast<int>(frames.size() - measured.size());
  s.ranges = frames.front().ranges;
  for (size_t i = 1; i < frames.size(); ++i) {
    if (frames[i].ranges.size() != s.ranges.size()) throw Error("depth-eval: frames broken down by different ranges");
    for (size_t k = 0; k < s.ranges.size(); ++k) {
      const DepthRangeError& add = frames[i].ranges[k];
      DepthRangeError& sum = s.ranges[k];
      if (add.from_mm != sum.from_mm || add.to_mm != sum.to_mm)
        throw Error("depth-eval: frames broken down by different ranges");
      sum.pixels += add.pixels;
      sum.error_sum_mm += add.error_sum_mm;
      sum.abs_error_sum_mm += add.abs_error_sum_mm;
      sum.ratio_sum += add.ratio_sum;
    }
  }
  const auto stats = [&](double DepthFrameMetrics::*field, double* mean, double* stddev) {
    double sum = 0, sq = 0;
    for (const auto& f : measured) sum += f.*field;
    *mean = sum / measured.size();
    for (const auto& f : measured) sq += (f.*field - *mean) * (f.*field - *mean);
    if (stddev) *stddev = std::sqrt(sq / measured.size());
  };
  stats(&DepthFrameMetrics::mae_mm, &s.mae_mean_mm, &s.mae_std_mm);
  stats(&DepthFrameMetrics::rmse_mm, &s.rmse_mean_mm, &s.rmse_std_mm);
  stats(&DepthFrameMetrics::ncc, &s.ncc_mean, nullptr);
  stats(&DepthFrameMetrics::ssim, &s.ssim_mean, nullptr);
  stats(&DepthFrameMetrics::scale_drift, &s.scale_drift_mean, &s.scale_drift_std);
  return s;
}

std::string DepthMetrics::Table() const {
  char buffer[512];
  std::string table = Cat("frames        ", frames);
  if (frames_without_truth > 0) table += Cat("  (and ", frames_without_truth, " without valid true depth, left out)");
  std::snprintf(buffer, sizeof(buffer),
                "\nSSIM          %.3f\nNCC           %.3f\nMAE (mm)      %.3f +- %.3f\n"
                "RMSE (mm)     %.3f +- %.3f\nscale drift   %.3f +- %.3f\n",
                ssim_mean, ncc_mean, mae_mean_mm, mae_std_mm, rmse_mean_mm, rmse_std_mm, scale_drift_mean,
                scale_drift_std);
  table += buffer;
  if (!ranges.empty()) table += "by true depth (mm)  pixels     mean error (mm)  mean |error| (mm)  est / true\n";
  for (const DepthRangeError& r : ranges) {
    if (r.pixels > 0)
      std::snprintf(buffer, sizeof(buffer), "%6.1f - %6.1f     %-10ld %+15.2f  %17.2f  %10.3f\n", r.from_mm, r.to_mm,
                    r.pixels, r.MeanErrorMm(), r.MeanAbsErrorMm(), r.MeanRatio());
    else
      std::snprintf(buffer, sizeof(buffer), "%6.1f - %6.1f     %-10d %15s  %17s  %10s\n", r.from_mm, r.to_mm, 0, "n/a",
                    "n/a", "n/a");
    table += buffer;
  }
  return table;
}

std::string DepthMetrics::Json() const {
  nlohmann::ordered_json by_true_depth = nlohmann::ordered_json::array();
  for (const DepthRangeError& r : ranges)
    by_true_depth.push_back({{"from_mm", r.from_mm},
                             {"to_mm", r.to_mm},
                             {"pixels", r.pixels},
                             {"mean_error_mm", r.MeanErrorMm()},
                             {"mean_abs_error_mm", r.MeanAbsErrorMm()},
                             {"est_over_true", r.MeanRatio()}});
  return JsonText({{"frames", frames},
                   {"frames_without_truth", frames_without_truth},
                   {"ssim", ssim_mean},
                   {"ncc", ncc_mean},
                   {"mae_mm", mae_mean_mm},
                   {"mae_std_mm", mae_std_mm},
                   {"rmse_mm", rmse_mean_mm},
                   {"rmse_std_mm", rmse_std_mm},
                   {"scale_drift", scale_drift_mean},
                   {"scale_drift_std", scale_drift_std},
                   {"by_true_depth", by_true_depth}});
}

}  // namespace ddvnb
