#include "core/trajectory_plot.h"

#include <opencv2/imgproc.hpp>

namespace ddvnb {

cv::Mat3b PlotTrajectories(const Trajectory& estimate, const Trajectory& ground_truth,
                           const std::vector<Segment3d>& centreline,
                           const std::vector<Eigen::Vector3f>& surface_points_mm, int panel_size,
                           const std::vector<cv::Scalar>& centreline_colors) {
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3f& x : surface_points_mm) box.extend(x.cast<double>());
  for (const auto* trajectory : {&estimate, &ground_truth})
    for (const StampedPose& p : *trajectory) box.extend(p.world_from_cam.translation());
  for (const Segment3d& s : centreline) {
    box.extend(s.first);
    box.extend(s.second);
  }
  if (box.isEmpty()) box.extend(Eigen::Vector3d::Zero());
  const double extent = std::max(box.sizes().maxCoeff(), 1.0) * 1.1;
  const Eigen::Vector3d centre = box.center();
  const int axes[3][2] = {{0, 1}, {0, 2}, {1, 2}};
  const char* names[3] = {"x-y", "x-z", "y-z"};
  cv::Mat3b canvas(panel_size, 3 * panel_size, cv::Vec3b(255, 255, 255));
  for (int p = 0; p < 3; ++p) {
    const int a = axes[p][0], b = axes[p][1];
    const auto pixel = [&](const Eigen::Vector3d& x) {
      return cv::Point(int(p * panel_size + panel_size / 2 + (x[a] - centre[a]) / extent * panel_size),
                       int(panel_size / 2 - (x[b] - centre[b]) / extent * panel_size));
    };
    for (const Eigen::Vector3f& x : surface_points_mm) {
      const cv::Point q = pixel(x.cast<double>());
      if (q.x >= p * panel_size && q.x < (p + 1) * panel_size && q.y >= 0 && q.y < panel_size)
        canvas(q) = cv::Vec3b(225, 225, 225);
    }
    for (size_t i = 0; i < centreline.size(); ++i)
      cv::line(canvas, pixel(centreline[i].first), pixel(centreline[i].second),
               i < centreline_colors.size() ? centreline_colors[i] : cv::Scalar(200, 200, 200), 2);
    const auto draw = [&](const Trajectory& t, const cv::Scalar& color) {
      for (size_t i = 1; i < t.size(); ++i)
        cv::line(canvas, pixel(t[i - 1].world_from_cam.translation()), pixel(t[i].world_from_cam.translation()), color,
                 2, cv::LINE_AA);
    };
    draw(ground_truth, cv::Scalar(60, 170, 60));
    draw(estimate, cv::Scalar(0, 140, 255));
    cv::rectangle(canvas, cv::Rect(p * panel_size, 0, panel_size, panel_size), cv::Scalar(80, 80, 80));
    cv::putText(canvas, names[p], cv::Point(p * panel_size + 8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0));
  }
  // 10 mm scale bar and legend.
  const int bar = int(10 / extent * panel_size);
  cv::line(canvas, cv::Point(10, panel_size - 15), cv::Point(10 + bar, panel_size - 15), cv::Scalar(0, 0, 0), 2);
  cv::putText(canvas, "10 mm", cv::Point(14 + bar, panel_size - 10), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0));
  // The legend names only what is drawn: a video tracked without ground truth shows none.
  int legend_y = panel_size - 12;
  const auto legend = [&](const char* text, const cv::Scalar& color) {
    cv::putText(canvas, text, cv::Point(panel_size - 90, legend_y), cv::FONT_HERSHEY_SIMPLEX, 0.4, color);
    legend_y -= 16;
  };
  if (!ground_truth.empty()) legend("ground truth", cv::Scalar(60, 170, 60));
  if (!estimate.empty()) legend("estimate", cv::Scalar(0, 140, 255));
  return canvas;
}

}  // namespace ddvnb
