#pragma once
// Learning curves and other y(x) series as a picture: one panel per group of series, stacked vertically, each with
// its own y range (min and max labelled), a legend and a shared x label. Trainers write one per epoch.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace ddvnb {

struct CurveSeries {
  std::string name;
  std::vector<double> x, y;  // equal lengths; non-finite points are skipped
};

struct CurvePanel {
  std::string title;
  std::vector<CurveSeries> series;
};

// Panels of width x panel_height pixels; series colours cycle through a fixed palette.
cv::Mat3b PlotCurves(const std::vector<CurvePanel>& panels, const std::string& x_label, int width = 640,
                     int panel_height = 220);

}  // namespace ddvnb
