#pragma once
// Where the scope is in the airway and the way to a target: the branch, the distance along the centreline from
// the carina, and the route's remaining length and next branch, as a navigation display shows them.
#include <string>

#include <Eigen/Core>

#include "sim/airway_tree.h"

namespace ddvnb {

// A place on the centreline: a branch and the arc length along its axis from the branch's start.
struct AirwayLocation {
  int branch = 0;
  double arc_mm = 0;
};

// The centreline place nearest to a point (in the branch whose lumen it lies deepest in).
AirwayLocation Locate(const AirwayTree& tree, const Eigen::Vector3d& point_mm);
// The end of a branch: where a target branch is reached.
AirwayLocation EndOf(const AirwayTree& tree, int branch);

// Along the centreline from the carina (the trachea's end): negative in the trachea, above it.
double FromCarinaMm(const AirwayTree& tree, const AirwayLocation& at);

struct Guidance {
  double to_target_mm = 0;  // along the centreline: back up to the branch point the routes share, then down
  int next_branch = -1;     // the next branch to enter (the parent while withdrawing); -1 in the target's branch
};

Guidance GuideTo(const AirwayTree& tree, const AirwayLocation& from, const AirwayLocation& target);

}  // namespace ddvnb
