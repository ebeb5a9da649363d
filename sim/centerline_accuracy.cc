#include "sim/centerline_accuracy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/error.h"

namespace ddvnb {

std::string CenterlineAccuracy::BriefReport() const {
  std::ostringstream counts;
  for (const auto& [generation, count] : true_count) {
    const auto found = extracted_count.find(generation);
    counts << (generation ? " " : "") << generation << ":" << (found == extracted_count.end() ? 0 : found->second)
           << "/" << count;
  }
  return Cat("centerline accuracy: ", 100 * points_near_axis, " % of ", points, " points near a true axis; worst ",
             "covered branch ", worst_covered_branch, " at ", 100 * worst_coverage, " %; branches per generation ",
             "(found/true) ", counts.str(), SameBranchCounts() ? " (the same)" : " (differ)", "; ", lobe_mismatches,
             " lobe mismatches; radius error <= ", max_radius_error_mm, " mm");
}

CenterlineAccuracy CompareCenterlines(const AirwayTree& truth_model, const AirwayTree& extracted,
                                      const Eigen::Isometry3d& scanner_from_model) {
  AirwayTree truth = truth_model;
  for (Branch& b : truth.branches) {
    b.start_mm = scanner_from_model * b.start_mm;
    b.end_mm = scanner_from_model * b.end_mm;
    for (CenterlinePoint& p : b.polyline) p.position_mm = scanner_from_model * p.position_mm;
  }
  CenterlineAccuracy accuracy;
  std::vector<Eigen::Vector3d> extracted_points;
  int near = 0;
  for (const Branch& b : extracted.branches) {
    const std::vector<CenterlinePoint> points = b.AxisPoints();
    for (const CenterlinePoint& p : points) {
      extracted_points.push_back(p.position_mm);
      double best = std::numeric_limits<double>::infinity();
      for (const Branch& t : truth.branches)
        best = std::min(best, t.Project(p.position_mm).distance_mm / std::max(1.0, 0.3 * t.radius_mm));
      near += best <= 1;
    }
    ++accuracy.extracted_count[b.generation];
    const Branch& t = truth.branches[truth.BranchAt(points[3 * points.size() / 4].position_mm)];
    accuracy.lobe_mismatches += b.lobe != t.lobe;
    accuracy.max_radius_error_mm = std::max(accuracy.max_radius_error_mm, std::abs(b.radius_mm - t.radius_mm));
  }
  accuracy.points = static_cast<int>(extracted_points.size());
  accuracy.points_near_axis = double(near) / std::max(accuracy.points, 1);
  const int last = truth.MaxGeneration();
  std::vector<int> visible_generation(truth.branches.size(), 0);
  for (const Branch& t : truth.branches) {
    if (t.parent >= 0)
      visible_generation[t.id] = visible_generation[t.parent] + (truth.branches[t.parent].children.size() > 1);
    if (t.children.size() != 1) ++accuracy.true_count[visible_generation[t.id]];
    if (t.generation == last) continue;
    int covered = 0, samples = 0;
    for (double s = 0; s <= t.AxisLength(); s += 0.5) {
      if (t.parent >= 0 && s < truth.branches[t.parent].radius_mm) continue;
      const Eigen::Vector3d q = t.AxisPoint(s);
      ++samples;
      double best = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector3d& p : extracted_points) best = std::min(best, (p - q).norm());
      covered += best <= std::max(1.0, 0.3 * t.radius_mm) + 0.5;
    }
    if (samples > 0 && double(covered) / samples < accuracy.worst_coverage) {
      accuracy.worst_coverage = double(covered) / samples;
      accuracy.worst_covered_branch = t.id;
    }
  }
  return accuracy;
}

}  // namespace ddvnb
