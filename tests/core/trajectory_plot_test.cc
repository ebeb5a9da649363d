#include "core/trajectory_plot.h"

#include <gtest/gtest.h>

namespace ddvnb {
namespace {

constexpr int kPanel = 200;
const cv::Vec3b kEstimate(0, 140, 255), kTruth(60, 170, 60), kSurface(225, 225, 225);

Trajectory Line(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  Trajectory t;
  for (int i = 0; i <= 10; ++i) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = from + (to - from) * (i / 10.0);
    t.push_back({i * 0.1, pose});
  }
  return t;
}

int PixelsOf(const cv::Mat3b& image, const cv::Vec3b& colour) {
  int n = 0;
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x) n += image(y, x) == colour;
  return n;
}

// Where trajectory_plot.cc puts a point: the box of everything drawn, its centre mid-panel, 1.1 times its largest side across.
cv::Point Projected(int panel, double a, double b, double centre_a, double centre_b, double extent) {
  return cv::Point(int(panel * kPanel + kPanel / 2 + (a - centre_a) / (1.1 * extent) * kPanel),
                   int(kPanel / 2 - (b - centre_b) / (1.1 * extent) * kPanel));
}

TEST(TrajectoryPlot, TheEstimateLandsWhereItsPositionsSayAndTheLegendNamesOnlyWhatIsDrawn) {
  // Along x from 0 to 100 mm: the box is 100 mm wide, centred at x = 50.
  const cv::Mat3b plot = PlotTrajectories(Line({0, 0, 0}, {100, 0, 0}), {}, {}, {}, kPanel);
  ASSERT_EQ(plot.rows, kPanel);
  ASSERT_EQ(plot.cols, 3 * kPanel);
  for (double x : {10.0, 50.0, 90.0}) {
    EXPECT_EQ(plot(Projected(0, x, 0, 50, 0, 100)), kEstimate) << "x-y, x = " << x;
    EXPECT_EQ(plot(Projected(1, x, 0, 50, 0, 100)), kEstimate) << "x-z, x = " << x;
  }
  EXPECT_EQ(plot(Projected(0, 50, 20, 50, 0, 100)), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(PixelsOf(plot, kTruth), 0) << "no ground truth, so no green, not even in the legend";
  const cv::Mat3b with_truth = PlotTrajectories(Line({0, 0, 0}, {100, 0, 0}), Line({0, 10, 0}, {100, 10, 0}), {}, {}, kPanel);
  EXPECT_GT(PixelsOf(with_truth, kTruth), 0);
  EXPECT_EQ(with_truth(Projected(0, 50, 10, 50, 5, 100)), kTruth);
}

TEST(TrajectoryPlot, TheAirwaySurfaceIsDrawnBehindAndWidensTheView) {
  // A CT-derived mesh has no centreline: its vertices are the airway in the picture, and the view holds them all.
  const std::vector<Eigen::Vector3f> surface = {{-100, 0, 0}, {200, 0, 50}, {50, 100, 0}};
  const cv::Mat3b plot = PlotTrajectories(Line({0, 0, 0}, {100, 0, 0}), {}, {}, surface, kPanel);
  // The box: x -100..200, y 0..100, z 0..50; 300 mm its largest side.
  EXPECT_EQ(plot(Projected(0, -100, 0, 50, 50, 300)), kSurface);
  EXPECT_EQ(plot(Projected(0, 50, 100, 50, 50, 300)), kSurface);
  EXPECT_EQ(plot(Projected(1, 200, 50, 50, 25, 300)), kSurface);
  EXPECT_EQ(plot(Projected(2, 100, 0, 50, 25, 300)), kSurface);  // y-z: (50, 100, 0)
  EXPECT_EQ(plot(Projected(0, 50, 0, 50, 50, 300)), kEstimate);
}

}  // namespace
}  // namespace ddvnb
