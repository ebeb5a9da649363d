#include "core/curve_plot.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/test_util.h"

namespace ddvnb {
namespace {

// The first palette colour near a pixel (anti-aliased lines: look in a 3x3 window).
bool FirstColourNear(const cv::Mat3b& image, cv::Point p) {
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const cv::Vec3b c = image(p.y + dy, p.x + dx);
      if (std::abs(c[0] - 40) < 30 && std::abs(c[1] - 140) < 30 && std::abs(c[2] - 255) < 30) return true;
    }
  return false;
}

TEST(CurvePlot, SeriesLandWhereTheirValuesSay) {
  CurveSeries diagonal{"y = x", {0, 0.5, 1}, {10, 15, 20}};
  CurveSeries flat{"constant", {0, 1}, {3, 3}};
  const int width = 400, height = 200;
  const cv::Mat3b image = PlotCurves({{"rising", {diagonal}}, {"flat", {flat}}}, "epoch", width, height);
  ASSERT_EQ(image.rows, 2 * height);
  ASSERT_EQ(image.cols, width);
  // Plot area: 70 px left, 12 right, 26 top, 24 bottom margins (curve_plot.cc).
  const int plot_w = width - 82, plot_h = height - 50;
  const auto at = [&](int panel, double fx, double fy) {
    return cv::Point(70 + int(std::lround(fx * plot_w)), panel * height + 26 + int(std::lround((1 - fy) * plot_h)));
  };
  EXPECT_TRUE(FirstColourNear(image, at(0, 0.5, 0.5)));   // (0.5, 15) is the middle of [10, 20]
  EXPECT_TRUE(FirstColourNear(image, at(0, 0.25, 0.25)));
  EXPECT_FALSE(FirstColourNear(image, at(0, 0.25, 0.75)));
  EXPECT_TRUE(FirstColourNear(image, at(1, 0.3, 0.5)));   // a constant is drawn mid-panel
  EXPECT_ERROR_MENTIONS(PlotCurves({{"bad", {{"broken", {0, 1}, {1}}}}}, "x"), "broken");
}

}  // namespace
}  // namespace ddvnb
