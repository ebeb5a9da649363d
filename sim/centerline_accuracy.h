#pragma once
// An extracted centreline against a true one (a generated airway's, for its CT-like surface): how much of it lies
// on the true axes, how much of the true axes it covers, the branches per generation, the lobes and the radii.
#include <map>
#include <string>

#include <Eigen/Geometry>

#include "sim/airway_tree.h"

namespace ddvnb {

struct CenterlineAccuracy {
  int points = 0;
  double points_near_axis = 0;  // the fraction of extracted points within max(1 mm, 0.3 r) of a true axis
  // Of the true branches above the last generation, the least covered fraction of the axis (from where it leaves
  // its parent's lumen), a sample covered within max(1 mm, 0.3 r) + 0.5 mm of an extracted point.
  double worst_coverage = 1;
  int worst_covered_branch = -1;
  // Branches per generation. A true branch with one child (a generated one whose sibling did not fit) is one tube
  // with it, which no surface can tell apart: the truth counts them as one, of the first one's generation.
  std::map<int, int> true_count, extracted_count;
  int lobe_mismatches = 0;   // extracted branches whose lobe is not that of the true branch their distal quarter lies in
  double max_radius_error_mm = 0;  // of an extracted branch's radius from that true branch's
  bool SameBranchCounts() const { return true_count == extracted_count; }
  std::string BriefReport() const;
};

// `truth` in the model's frame; `extracted` in the frame scanner_from_model moves it to.
CenterlineAccuracy CompareCenterlines(const AirwayTree& truth, const AirwayTree& extracted,
                                      const Eigen::Isometry3d& scanner_from_model = Eigen::Isometry3d::Identity());

}  // namespace ddvnb
