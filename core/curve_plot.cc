#include "core/curve_plot.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace ddvnb {

namespace {
const cv::Scalar kPalette[] = {{40, 140, 255}, {90, 200, 60}, {230, 120, 40}, {200, 60, 200}, {60, 200, 220},
                               {120, 120, 240}, {200, 200, 80}};
constexpr int kMarginLeft = 70, kMarginRight = 12, kMarginTop = 26, kMarginBottom = 24;

std::string Short(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.4g", v);
  return text;
}
}  // namespace

cv::Mat3b PlotCurves(const std::vector<CurvePanel>& panels, const std::string& x_label, int width, int panel_height) {
  if (panels.empty()) throw Error("PlotCurves: no panels");
  cv::Mat3b image(int(panels.size()) * panel_height, width, cv::Vec3b(250, 250, 250));
  double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min;
  for (const CurvePanel& panel : panels)
    for (const CurveSeries& s : panel.series) {
      if (s.x.size() != s.y.size()) throw Error(Cat("PlotCurves: series ", s.name, " has unequal x and y"));
      for (double x : s.x)
        if (std::isfinite(x)) x_min = std::min(x_min, x), x_max = std::max(x_max, x);
    }
  if (!(x_max > x_min)) x_min -= 0.5, x_max += 0.5;
  const int plot_w = width - kMarginLeft - kMarginRight, plot_h = panel_height - kMarginTop - kMarginBottom;
  for (size_t p = 0; p < panels.size(); ++p) {
    const CurvePanel& panel = panels[p];
    const int top = int(p) * panel_height + kMarginTop;
    double y_min = std::numeric_limits<double>::infinity(), y_max = -y_min;
    for (const CurveSeries& s : panel.series)
      for (size_t i = 0; i < s.y.size(); ++i)
        if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) y_min = std::min(y_min, s.y[i]), y_max = std::max(y_max, s.y[i]);
    if (!std::isfinite(y_min)) y_min = 0, y_max = 1;
    if (!(y_max > y_min)) y_min -= 0.5, y_max += 0.5;
    const auto to_pixel = [&](double x, double y) {
      return cv::Point(kMarginLeft + int(std::lround((x - x_min) / (x_max - x_min) * plot_w)),
                       top + int(std::lround((y_max - y) / (y_max - y_min) * plot_h)));
    };
    cv::rectangle(image, cv::Rect(kMarginLeft, top, plot_w + 1, plot_h + 1), cv::Scalar(160, 160, 160));
    cv::putText(image, panel.title, {kMarginLeft, top - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {30, 30, 30}, 1, cv::LINE_AA);
    cv::putText(image, Short(y_max), {4, top + 10}, cv::FONT_HERSHEY_SIMPLEX, 0.38, {60, 60, 60}, 1, cv::LINE_AA);
    cv::putText(image, Short(y_min), {4, top + plot_h}, cv::FONT_HERSHEY_SIMPLEX, 0.38, {60, 60, 60}, 1, cv::LINE_AA);
    for (size_t k = 0; k < panel.series.size(); ++k) {
      const CurveSeries& s = panel.series[k];
      const cv::Scalar colour = kPalette[k % std::size(kPalette)];
      std::vector<cv::Point> points;
      for (size_t i = 0; i < s.x.size(); ++i)
        if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) points.push_back(to_pixel(s.x[i], s.y[i]));
      if (points.size() == 1) cv::circle(image, points[0], 2, colour, cv::FILLED, cv::LINE_AA);
      if (points.size() > 1) cv::polylines(image, points, false, colour, 2, cv::LINE_AA);
      const cv::Point legend(kMarginLeft + plot_w - 150, top + 14 + 14 * int(k));
      cv::line(image, legend, legend + cv::Point(16, 0), colour, 2, cv::LINE_AA);
      cv::putText(image, s.name, legend + cv::Point(20, 4), cv::FONT_HERSHEY_SIMPLEX, 0.38, {30, 30, 30}, 1, cv::LINE_AA);
    }
    cv::putText(image, Cat(x_label, " ", Short(x_min), " - ", Short(x_max)), {kMarginLeft, top + plot_h + 17},
                cv::FONT_HERSHEY_SIMPLEX, 0.38, {60, 60, 60}, 1, cv::LINE_AA);
  }
  return image;
}

}  // namespace ddvnb
