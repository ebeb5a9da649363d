#include "core/trajectory_io.h"

#include <charconv>
#include <cmath>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/se3.h"

namespace ddvnb {
namespace {

constexpr const char* kFieldNames[8] = {"timestamp", "tx", "ty", "tz", "qx", "qy", "qz", "qw"};

std::vector<std::string> SplitWhitespace(const std::string& line) {
  std::vector<std::string> fields;
  std::istringstream in(line);
  for (std::string field; in >> field;) fields.push_back(field);
  return fields;
}

}  // namespace

std::string FormatExact(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

Trajectory ParseTumTrajectory(const std::string& text, const std::string& source) {
  Trajectory trajectory;
  std::istringstream in(text);
  int line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::vector<std::string> fields = SplitWhitespace(line);
    if (fields.size() != 8)
      throw Error(Cat(source, ":", line_number, ": expected 8 fields (timestamp tx ty tz qx qy qz qw), got ",
                      fields.size()));
    double values[8];
    for (int i = 0; i < 8; ++i) {
      const std::string& field = fields[i];
      const auto result = std::from_chars(field.data(), field.data() + field.size(), values[i]);
      if (result.ec != std::errc() || result.ptr != field.data() + field.size())
        throw Error(Cat(source, ":", line_number, ": field ", kFieldNames[i], " is not a number ('", field, "')"));
      if (!std::isfinite(values[i]))
        throw Error(Cat(source, ":", line_number, ": field ", kFieldNames[i], " is not finite ('", field, "')"));
    }
    Eigen::Quaterniond q(values[7], values[4], values[5], values[6]);
    if (std::abs(q.norm() - 1.0) > 1e-3)
      throw Error(Cat(source, ":", line_number, ": quaternion (qx qy qz qw) must have norm 1 (got ", q.norm(), ")"));
    // Poses are matched to frames and to each other by their order; a file out of time order is no trajectory.
    if (!trajectory.empty() && !(values[0] > trajectory.back().timestamp_s))
      throw Error(Cat(source, ":", line_number, ": timestamps must increase (", fields[0], " after ",
                      FormatExact(trajectory.back().timestamp_s), ")"));
    StampedPose pose;
    pose.timestamp_s = values[0];
    pose.world_from_cam.linear() = q.normalized().toRotationMatrix();
    pose.world_from_cam.translation() = Eigen::Vector3d(values[1], values[2], values[3]);
    trajectory.push_back(pose);
  }
  return trajectory;
}

Trajectory ReadTumTrajectory(const std::string& path) { return ParseTumTrajectory(ReadFile(path), path); }

std::string FormatTumTrajectory(const Trajectory& trajectory, const std::string& comment) {
  std::ostringstream out;
  out << "# timestamp tx ty tz qx qy qz qw (world_from_cam, mm, s)\n";
  if (!comment.empty()) {
    std::istringstream lines(comment);
    for (std::string line; std::getline(lines, line);) out << "# " << line << "\n";
  }
  for (const StampedPose& pose : trajectory) {
    if (!IsValidPose(pose.world_from_cam, 1e-6) || !std::isfinite(pose.timestamp_s))
      throw Error(Cat("trajectory: pose at timestamp ", pose.timestamp_s, " is not a finite rigid transform"));
    Eigen::Quaterniond q(pose.world_from_cam.linear());
    if (q.w() < 0) q.coeffs() = -q.coeffs();  // one sign for one rotation
    const Eigen::Vector3d& t = pose.world_from_cam.translation();
    out << FormatExact(pose.timestamp_s) << ' ' << FormatExact(t.x()) << ' ' << FormatExact(t.y()) << ' '
        << FormatExact(t.z()) << ' ' << FormatExact(q.x()) << ' ' << FormatExact(q.y()) << ' ' << FormatExact(q.z())
        << ' ' << FormatExact(q.w()) << '\n';
  }
  return out.str();
}

void WriteTumTrajectory(const std::string& path, const Trajectory& trajectory, const std::string& comment) {
  WriteFileAtomically(path, FormatTumTrajectory(trajectory, comment));
}

}  // namespace ddvnb
