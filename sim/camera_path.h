#pragma once
// Bronchoscope trajectories as a bronchoscopist surveys: from the trachea along the centreline to a peripheral
// target, a pause there, withdrawal to the carina and on to a target in the other lung, and out again. Each leg
// is a smooth spline inside the lumen with a margin from the wall; the camera looks ahead (distally, also while
// withdrawn) with hand jitter and roll, at a varying speed with pauses at carinas and small back-ups.
#include <cstdint>
#include <string>
#include <vector>

#include "core/trajectory_io.h"
#include "sim/airway_tree.h"

namespace ddvnb {

class ConfigReader;

// The most frames one path may have: enough for any bronchoscopy, and a bound on what a typo can allocate.
inline constexpr int kMaxPathFrames = 1000000;

struct PathOptions {
  int frames = 0;                      // 0: the whole procedure (its length follows from the route); N: its first N
  double fps = 30;
  int targets = 2;                     // peripheral targets, each in another lung than the one before
  int target_branch = -1;              // the first target; -1: random
  int target_generation = 5;           // random targets: of this generation, or the deepest the scope reaches
  std::string side = "any";            // the first random target in the "right" or "left" lung, or "any"
  double target_pause_s = 2.0;         // at each target
  double speed_min_mm_s = 3, speed_max_mm_s = 15;
  double start_depth_mm = 15;          // first pose, below the trachea's entry
  double wall_margin_mm = 2.0;         // camera centre at least this far from the wall; the route ends before
                                       // the first branch narrower than this plus scope_clearance_mm
  double scope_clearance_mm = 0.5;
  double lateral_wander = 0.4;         // off-axis wander, as a fraction of the free radius
  double look_ahead_mm = 8;            // the camera looks at the path this far ahead
  double jitter_deg = 2.5;             // hand tremor of the viewing direction
  double roll_deg = 25;                // slow roll around the optical axis
  double pause_probability = 0.5;      // at each carina
  double pause_s = 0.8;
  double backup_probability = 0.3;     // at each carina, after a pause
  double backup_mm = 4;

  void Check(const std::string& context = "path") const;
};

PathOptions ReadPathOptions(const ConfigReader& section);

struct PathSummary {
  std::vector<std::vector<int>> routes;  // per target entered: branch ids, trachea first (cut where branches get
                                         // too narrow for the scope)
  std::vector<int> requested_targets;
  int frames = 0;
  bool whole_procedure = false;          // false where `frames` truncated it
  int targets_reached = 0, deepest_generation = 0;
  double travelled_mm = 0, withdrawn_mm = 0;  // of the camera centre; of the arc length travelled back out
  double min_wall_clearance_mm = 0;      // of the camera centre, from the tree's signed distance
  int pauses = 0, backups = 0;
  std::string BriefReport() const;
};

Trajectory PlanPath(const AirwayTree& tree, const PathOptions& options, uint64_t seed, PathSummary* summary = nullptr);

// `count` first poses of procedures that begin anywhere from `from_mm` to `to_mm` below the trachea's entry (drawn
// uniformly; `to_mm` at most 10 mm short of the carina), each planned with a seed of its own: off the axis, the view
// and the roll as the simulator's procedures begin. Pose k at k / fps s. What the tracker's automatic start is
// measured on (a video begins wherever the scope is when recording starts).
Trajectory PlanStarts(const AirwayTree& tree, const PathOptions& options, int count, double from_mm, double to_mm,
                      uint64_t seed);

}  // namespace ddvnb
