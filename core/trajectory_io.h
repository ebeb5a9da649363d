#pragma once
// TUM trajectories (evo-compatible): `timestamp tx ty tz qx qy qz qw` per line, camera-to-world
// (world_from_cam), mm, scalar-last quaternion, `#` comments; written at full (round-trip) precision.
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace ddvnb {

struct StampedPose {
  double timestamp_s = 0.0;
  Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();
};
using Trajectory = std::vector<StampedPose>;

// Skips blank and `#` lines. A line without 8 fields, a non-numeric or non-finite field, a quaternion whose norm
// is not 1 (within 1e-3), or a timestamp not above the previous one is an Error naming the file and the line.
Trajectory ReadTumTrajectory(const std::string& path);
// Parses TUM text; `source` names it in messages.
Trajectory ParseTumTrajectory(const std::string& text, const std::string& source);

// `comment` lines are written after the column header, each prefixed with "# ".
void WriteTumTrajectory(const std::string& path, const Trajectory& trajectory, const std::string& comment = "");
std::string FormatTumTrajectory(const Trajectory& trajectory, const std::string& comment = "");

// Shortest decimal text that reads back to the same double.
std::string FormatExact(double value);

}  // namespace ddvnb
