#pragma once
// A picture of a trajectory: three orthogonal views (x-y, x-z, y-z, world mm) of the estimate (orange) over the
// ground truth (green, when given), with the airway behind: its surface's vertices (pale grey; a CT-derived mesh
// has nothing else) and its centreline segments (grey, when known), a scale bar and a legend of what is drawn.
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/trajectory_io.h"

namespace ddvnb {

using Segment3d = std::pair<Eigen::Vector3d, Eigen::Vector3d>;

// `centreline_colors` (BGR, one per segment) colour the centreline; empty, it is grey.
cv::Mat3b PlotTrajectories(const Trajectory& estimate, const Trajectory& ground_truth,
                           const std::vector<Segment3d>& centreline,
                           const std::vector<Eigen::Vector3f>& surface_points_mm = {}, int panel_size = 400,
                           const std::vector<cv::Scalar>& centreline_colors = {});

}  // namespace ddvnb
