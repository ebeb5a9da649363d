#pragma once
// Localisation metrics of DESIGN.md: per-frame position error e = |t_est - t_gt| (mm, no alignment: both live
// in the CT frame); ATE = mean +- std of e, RMSE, median; SR-5 / SR-10 = % of frames with e < 5 / < 10 mm;
// rotation error = angle of R_gt^T R_est (deg), split into the optical axis' direction error and the roll about
// it (SplitViewAndRoll). RPE (relative pose error over `rpe_frames` frames, as in the TUM benchmark) measures the
// drift of the motion itself: of (G_i^-1 G_i+d)^-1 (E_i^-1 E_i+d), translation (mm), angle and roll (deg).
#include <string>
#include <vector>

#include "core/trajectory_io.h"

namespace ddvnb {

struct GroupMetrics;

struct TrajectoryMetrics {
  int frames = 0;              // estimated poses, each paired with a true one
  int ground_truth_frames = 0;  // poses of the truth: more than `frames` when the estimate covers part of it
  double ate_mean_mm = 0, ate_std_mm = 0, ate_rmse_mm = 0, ate_median_mm = 0, ate_max_mm = 0;
  double sr5_percent = 0, sr10_percent = 0;
  double rotation_mean_deg = 0, rotation_median_deg = 0, view_direction_mean_deg = 0, roll_mean_deg = 0;
  int rpe_frames = 0, rpe_pairs = 0;
  double rpe_translation_mean_mm = 0, rpe_rotation_mean_deg = 0, rpe_roll_mean_deg = 0;  // NaN without pairs
  std::vector<double> position_errors_mm, rotation_errors_deg;  // per associated frame
  std::string Table() const;  // a human-readable table
  // The same as a JSON object (RPE figures null without pairs); with `by_generation` (EvaluateTrajectoryGroups) an
  // object "by_generation" of a member a group: frames, ATE, SR-5, SR-10, rotation and roll.
  std::string Json(const std::vector<GroupMetrics>& by_generation = {}) const;
};

// Pairs each estimated pose with the ground-truth pose of the same timestamp (within `max_dt_s`); an estimate
// without a partner is an Error naming its timestamp: a silent partial match would hide a broken run. So are two
// poses of one time in either trajectory.
std::vector<std::pair<StampedPose, StampedPose>> AssociateByTimestamp(const Trajectory& gt, const Trajectory& est,
                                                                      double max_dt_s = 1e-3);

struct TrajectoryEvalOptions {
  double max_dt_s = 1e-3;  // the most two timestamps of one frame may differ
  int rpe_frames = 1;      // the frame gap of the relative pose error
  void Check() const;
};

TrajectoryMetrics EvaluateTrajectory(const Trajectory& gt, const Trajectory& est,
                                     const TrajectoryEvalOptions& options = {});

// The metrics of a part of the frames (e.g. the frames in one airway generation).
struct GroupMetrics {
  std::string name;
  TrajectoryMetrics metrics;  // without RPE: a group's frames need not follow one another
};

// Frame i of `gt` is in group group_of_gt[i], an index into `names`; groups without estimated frames are left out.
std::vector<GroupMetrics> EvaluateTrajectoryGroups(const Trajectory& gt, const Trajectory& est,
                                                   const std::vector<int>& group_of_gt,
                                                   const std::vector<std::string>& names,
                                                   const TrajectoryEvalOptions& options = {});
// A row a group: frames, ATE, SR-5, SR-10, rotation and roll.
std::string GroupTable(const std::vector<GroupMetrics>& groups, const std::string& title);

}  // namespace ddvnb
