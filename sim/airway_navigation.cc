#include "sim/airway_navigation.h"

#include <cmath>

#include "core/error.h"

namespace ddvnb {

AirwayLocation Locate(const AirwayTree& tree, const Eigen::Vector3d& point_mm) {
  const int branch = tree.BranchAt(point_mm);
  return {branch, tree.branches[branch].Project(point_mm).arc_mm};
}

AirwayLocation EndOf(const AirwayTree& tree, int branch) {
  if (branch < 0 || branch >= static_cast<int>(tree.branches.size()))
    throw Error(Cat("navigation: no branch ", branch, " (the airway has ", tree.branches.size(), ")"));
  return {branch, tree.branches[branch].AxisLength()};
}

double FromCarinaMm(const AirwayTree& tree, const AirwayLocation& at) {
  if (at.branch == 0) return at.arc_mm - tree.branches[0].AxisLength();
  double distance = at.arc_mm;
  for (int id = tree.branches[at.branch].parent; id > 0; id = tree.branches[id].parent)
    distance += tree.branches[id].AxisLength();
  return distance;
}

Guidance GuideTo(const AirwayTree& tree, const AirwayLocation& from, const AirwayLocation& target) {
  Guidance guidance;
  if (from.branch == target.branch) {
    guidance.to_target_mm = std::abs(target.arc_mm - from.arc_mm);
    return guidance;
  }
  const std::vector<int> up = tree.RouteTo(from.branch), down = tree.RouteTo(target.branch);
  size_t shared = 0;
  while (shared < up.size() && shared < down.size() && up[shared] == down[shared]) ++shared;
  const int branch_point = up[shared - 1];  // the deepest branch both routes pass (the trachea at least)
  const auto length = [&](int id) { return tree.branches[id].AxisLength(); };
  double distance = 0;
  if (from.branch == branch_point) {
    distance = length(from.branch) - from.arc_mm;  // on down to the branch's end, where the target's route leaves
  } else {
    distance = from.arc_mm;  // back to the branch's start
    for (size_t i = shared; i + 1 < up.size(); ++i) distance += length(up[i]);
    guidance.next_branch = tree.branches[from.branch].parent;
  }
  if (target.branch == branch_point) {
    distance += length(branch_point) - target.arc_mm;  // back up the shared branch from its end
  } else {
    for (size_t i = shared; i + 1 < down.size(); ++i) distance += length(down[i]);
    distance += target.arc_mm;
    if (from.branch == branch_point) guidance.next_branch = down[shared];
  }
  guidance.to_target_mm = distance;
  return guidance;
}

}  // namespace ddvnb
