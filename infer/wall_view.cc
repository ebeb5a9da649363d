#include "infer/wall_view.h"

#include <algorithm>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace ddvnb {

double DarkShare(const cv::Mat3b& frame, const cv::Mat1b& mask) {
  if (frame.empty()) throw Error("dark share: empty frame");
  if (!mask.empty() && mask.size() != frame.size())
    throw Error(Cat("dark share: mask is ", mask.cols, "x", mask.rows, ", frame ", frame.cols, "x", frame.rows));
  cv::Mat1b grey;
  cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
  cv::Mat1f smooth;
  grey.convertTo(smooth, CV_32F);
  const double sigma_px = 3.0 * std::max(frame.cols, frame.rows) / 128;
  cv::GaussianBlur(smooth, smooth, cv::Size(), sigma_px);
  std::vector<float> values;
  values.reserve(smooth.total());
  for (int v = 0; v < smooth.rows; ++v)
    for (int u = 0; u < smooth.cols; ++u)
      if (mask.empty() || mask(v, u)) values.push_back(smooth(v, u));
  if (values.empty()) return 0;
  // Counting does not need the order: the median is found in place.
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  const float half_median = 0.5f * values[values.size() / 2];
  const auto dark = std::count_if(values.begin(), values.end(), [&](float value) { return value < half_median; });
  return double(dark) / values.size();
}

}  // namespace ddvnb
