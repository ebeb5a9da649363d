#pragma once
// A picture of a trajectory: three orthogonal views (x-y, x-z, y-z, world mm) of the estimate (orange) over the
// ground truth (green, when given) and the airway's centreline segments (grey) behind, with a scale bar.
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/trajectory_io.h"

namespace ddvnb {

using Segment3d = std::pair<Eigen::Vector3d, Eigen::Vector3d>;

cv::Mat3b PlotTrajectories(const Trajectory& estimate, const Trajectory& ground_truth,
                           const std::vector<Segment3d>& centreline, int panel_size = 400);

}  // namespace ddvnb
