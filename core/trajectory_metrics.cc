#include "core/trajectory_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/json_text.h"
#include "core/se3.h"

namespace ddvnb {
namespace {
double Mean(const std::vector<double>& values) {
  return values.empty() ? 0 : std::accumulate(values.begin(), values.end(), 0.0) / values.size();
}

double Degrees(double rad) { return rad * 180 / M_PI; }

double Median(std::vector<double> values) {
  if (values.empty()) return 0;
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  if (values.size() % 2) return values[mid];
  return 0.5 * (values[mid] + *std::max_element(values.begin(), values.begin() + mid));
}
}  // namespace

std::vector<std::pair<StampedPose, StampedPose>> AssociateByTimestamp(const Trajectory& gt, const Trajectory& est,
                                                                      double max_dt_s) {
  if (gt.empty()) throw Error("eval: the ground-truth trajectory has no poses");
  if (est.empty()) throw Error("eval: the estimated trajectory has no poses");
  Trajectory sorted = gt;
  std::sort(sorted.begin(), sorted.end(),
            [](const StampedPose& a, const StampedPose& b) { return a.timestamp_s < b.timestamp_s; });
  // Poses closer in time than max_dt_s make the pairing ambiguous, and one frame counted twice skews every mean.
  for (size_t i = 1; i < sorted.size(); ++i)
    if (sorted[i].timestamp_s - sorted[i - 1].timestamp_s <= max_dt_s)
      throw Error(Cat("eval: the ground-truth trajectory has two poses at t = ", sorted[i].timestamp_s, " s (within ",
                      max_dt_s, " s)"));
  std::vector<bool> paired(sorted.size(), false);
  std::vector<std::pair<StampedPose, StampedPose>> pairs;
  for (const StampedPose& e : est) {
    const auto it = std::lower_bound(sorted.begin(), sorted.end(), e.timestamp_s,
                                     [](const StampedPose& p, double t) { return p.timestamp_s < t; });
    const StampedPose* best = nullptr;
    for (auto candidate : {it, it == sorted.begin() ? it : it - 1})
      if (candidate != sorted.end() &&
          (!best || std::abs(candidate->timestamp_s - e.timestamp_s) < std::abs(best->timestamp_s - e.timestamp_s)))
        best = &*candidate;
    if (!best || std::abs(best->timestamp_s - e.timestamp_s) > max_dt_s)
      throw Error(Cat("eval: estimated pose at t = ", e.timestamp_s, " s has no ground truth within ", max_dt_s,
                      " s (timestamps of the two files do not match)"));
    if (paired[best - sorted.data()])
      throw Error(Cat("eval: the estimated trajectory has two poses at t = ", best->timestamp_s, " s"));
    paired[best - sorted.data()] = true;
    pairs.emplace_back(*best, e);
  }
  return pairs;
}

void TrajectoryEvalOptions::Check() const {
  CheckOption(max_dt_s > 0, "eval", "max_dt_s", "must be > 0", max_dt_s);
  CheckOption(rpe_frames >= 1, "eval", "rpe_frames", "must be >= 1", rpe_frames);
}

TrajectoryMetrics EvaluateTrajectory(const Trajectory& gt, const Trajectory& est,
                                     const TrajectoryEvalOptions& options) {
  options.Check();
  auto pairs = AssociateByTimestamp(gt, est, options.max_dt_s);
  std::sort(pairs.begin(), pairs.end(),
            [](const auto& a, const auto& b) { return a.first.timestamp_s < b.first.timestamp_s; });
  TrajectoryMetrics m;
  m.frames = static_cast<int>(pairs.size());
  m.ground_truth_frames = static_cast<int>(gt.size());
  std::vector<double> view_deg, roll_deg;
  for (const auto& [g, e] : pairs) {
    m.position_errors_mm.push_back((e.world_from_cam.translation() - g.world_from_cam.translation()).norm());
    m.rotation_errors_deg.push_back(Degrees(RotationAngle(g.world_from_cam.linear(), e.world_from_cam.linear())));
    const ViewAndRoll split = SplitViewAndRoll(g.world_from_cam.linear().transpose() * e.world_from_cam.linear());
    view_deg.push_back(Degrees(split.view_direction_rad));
    roll_deg.push_back(Degrees(split.roll_rad));
  }
  m.view_direction_mean_deg = Mean(view_deg);
  m.roll_mean_deg = Mean(roll_deg);
  m.rpe_frames = options.rpe_frames;
  std::vector<double> rpe_mm, rpe_deg, rpe_roll_deg;
  for (size_t i = 0; i + options.rpe_frames < pairs.size(); ++i) {
    const auto& [g0, e0] = pairs[i];
    const auto& [g1, e1] = pairs[i + options.rpe_frames];
    const Eigen::Isometry3d error = RelativePose(RelativePose(g0.world_from_cam, g1.world_from_cam),
                                                 RelativePose(e0.world_from_cam, e1.world_from_cam));
    rpe_mm.push_back(error.translation().norm());
    rpe_deg.push_back(Degrees(RotationAngle(Eigen::Matrix3d::Identity(), error.linear())));
    rpe_roll_deg.push_back(Degrees(SplitViewAndRoll(error.linear()).roll_rad));
  }
  m.rpe_pairs = static_cast<int>(rpe_mm.size());
  // A trajectory no longer than the gap has no relative pose error (NaN), not a zero one.
  const double no_pairs = std::numeric_limits<double>::quiet_NaN();
  m.rpe_translation_mean_mm = m.rpe_pairs > 0 ? Mean(rpe_mm) : no_pairs;
  m.rpe_rotation_mean_deg = m.rpe_pairs > 0 ? Mean(rpe_deg) : no_pairs;
  m.rpe_roll_mean_deg = m.rpe_pairs > 0 ? Mean(rpe_roll_deg) : no_pairs;
  const std::vector<double>& err = m.position_errors_mm;
  const double n = err.size();
  m.ate_mean_mm = std::accumulate(err.begin(), err.end(), 0.0) / n;
  double squares = 0, deviations = 0;
  for (double x : err) {
    squares += x * x;
    deviations += (x - m.ate_mean_mm) * (x - m.ate_mean_mm);
  }
  m.ate_rmse_mm = std::sqrt(squares / n);
  m.ate_std_mm = std::sqrt(deviations / n);
  m.ate_median_mm = Median(err);
  m.ate_max_mm = *std::max_element(err.begin(), err.end());
  m.sr5_percent = 100.0 * std::count_if(err.begin(), err.end(), [](double x) { return x < 5; }) / n;
  m.sr10_percent = 100.0 * std::count_if(err.begin(), err.end(), [](double x) { return x < 10; }) / n;
  m.rotation_mean_deg = Mean(m.rotation_errors_deg);
  m.rotation_median_deg = Median(m.rotation_errors_deg);
  return m;
}

std::string TrajectoryMetrics::Table() const {
  char buffer[512];
  // An estimate that stops early is scored on the frames it has: say so beside the count.
  int length = std::snprintf(buffer, sizeof(buffer), "frames          %d", frames);
  if (ground_truth_frames > frames)
    length += std::snprintf(buffer + length, sizeof(buffer) - length, " (of %d in the ground truth)",
                            ground_truth_frames);
  length += std::snprintf(buffer + length, sizeof(buffer) - length,
                          "\nATE (mm)        %.3f +- %.3f  (RMSE %.3f, median %.3f, max %.3f)\n"
                          "SR-5 / SR-10    %.1f %% / %.1f %%\n"
                          "rotation (deg)  mean %.3f, median %.3f  (optical axis %.3f, roll %.3f)\n",
                          ate_mean_mm, ate_std_mm, ate_rmse_mm, ate_median_mm, ate_max_mm, sr5_percent,
                          sr10_percent, rotation_mean_deg, rotation_median_deg, view_direction_mean_deg,
                          roll_mean_deg);
  if (rpe_pairs > 0)
    std::snprintf(buffer + length, sizeof(buffer) - length, "RPE (%d frames) %.3f mm, %.3f deg (roll %.3f), %d pairs\n",
                  rpe_frames, rpe_translation_mean_mm, rpe_rotation_mean_deg, rpe_roll_mean_deg, rpe_pairs);
  else
    std::snprintf(buffer + length, sizeof(buffer) - length, "RPE (%d frames) n/a: no two frames %d apart\n",
                  rpe_frames, rpe_frames);
  return buffer;
}

std::vector<GroupMetrics> EvaluateTrajectoryGroups(const Trajectory& gt, const Trajectory& est,
                                                   const std::vector<int>& group_of_gt,
                                                   const std::vector<std::string>& names,
                                                   const TrajectoryEvalOptions& options) {
  options.Check();
  if (group_of_gt.size() != gt.size())
    throw Error(Cat("trajectory groups: ", group_of_gt.size(), " labels for ", gt.size(), " ground-truth poses"));
  for (int g : group_of_gt)
    if (g < 0 || g >= static_cast<int>(names.size())) throw Error(Cat("trajectory groups: no group ", g));
  // Each estimate goes with its partner's group (AssociateByTimestamp has checked that every one has a partner).
  const auto pairs = AssociateByTimestamp(gt, est, options.max_dt_s);
  std::vector<Trajectory> gt_parts(names.size()), est_parts(names.size());
  std::map<double, int> group_at;  // ground-truth timestamps are unique (AssociateByTimestamp checks)
  for (size_t i = 0; i < gt.size(); ++i) {
    gt_parts[group_of_gt[i]].push_back(gt[i]);
    group_at[gt[i].timestamp_s] = group_of_gt[i];
  }
  for (const auto& [g, e] : pairs) est_parts[group_at.at(g.timestamp_s)].push_back(e);
  std::vector<GroupMetrics> groups;
  for (size_t k = 0; k < names.size(); ++k) {
    if (est_parts[k].empty()) continue;
    GroupMetrics group{names[k], EvaluateTrajectory(gt_parts[k], est_parts[k], options)};
    group.metrics.rpe_pairs = 0;
    group.metrics.rpe_translation_mean_mm = group.metrics.rpe_rotation_mean_deg = group.metrics.rpe_roll_mean_deg =
        std::numeric_limits<double>::quiet_NaN();
    groups.push_back(std::move(group));
  }
  return groups;
}

std::string GroupTable(const std::vector<GroupMetrics>& groups, const std::string& title) {
  std::ostringstream out;
  char row[256];
  std::snprintf(row, sizeof(row), "%-14s %7s %9s %7s %7s %9s %9s\n", title.c_str(), "frames", "ATE mm", "SR-5",
                "SR-10", "rot deg", "roll deg");
  out << row;
  for (const GroupMetrics& g : groups) {
    const TrajectoryMetrics& m = g.metrics;
    std::snprintf(row, sizeof(row), "%-14s %7d %9.3f %6.1f%% %6.1f%% %9.3f %9.3f\n", g.name.c_str(), m.frames,
                  m.ate_mean_mm, m.sr5_percent, m.sr10_percent, m.rotation_mean_deg, m.roll_mean_deg);
    out << row;
  }
  return out.str();
}

std::string TrajectoryMetrics::Json(const std::vector<GroupMetrics>& by_generation) const {
  nlohmann::ordered_json report = {{"frames", frames},
                                   {"ground_truth_frames", ground_truth_frames},
                                   {"ate_mean_mm", ate_mean_mm},
                                   {"ate_std_mm", ate_std_mm},
                                   {"ate_rmse_mm", ate_rmse_mm},
                                   {"ate_median_mm", ate_median_mm},
                                   {"ate_max_mm", ate_max_mm},
                                   {"sr5_percent", sr5_percent},
                                   {"sr10_percent", sr10_percent},
                                   {"rotation_mean_deg", rotation_mean_deg},
                                   {"rotation_median_deg", rotation_median_deg},
                                   {"view_direction_mean_deg", view_direction_mean_deg},
                                   {"roll_mean_deg", roll_mean_deg},
                                   {"rpe_frames", rpe_frames},
                                   {"rpe_pairs", rpe_pairs},
                                   {"rpe_translation_mean_mm", rpe_translation_mean_mm},
                                   {"rpe_rotation_mean_deg", rpe_rotation_mean_deg},
                                   {"rpe_roll_mean_deg", rpe_roll_mean_deg}};
  if (!by_generation.empty()) {
    nlohmann::ordered_json& groups = report["by_generation"] = nlohmann::ordered_json::object();
    for (const GroupMetrics& g : by_generation) {
      const TrajectoryMetrics& m = g.metrics;
      groups[g.name] = {{"frames", m.frames},
                        {"ate_mean_mm", m.ate_mean_mm},
                        {"sr5_percent", m.sr5_percent},
                        {"sr10_percent", m.sr10_percent},
                        {"rotation_mean_deg", m.rotation_mean_deg},
                        {"roll_mean_deg", m.roll_mean_deg}};
    }
  }
  return JsonText(report);
}

}  // namespace ddvnb
