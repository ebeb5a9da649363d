#include "infer/start_eval.h"

#include <algorithm>
#include <chrono>

#include "core/error.h"
#include "core/json_number.h"
#include "core/se3.h"

namespace ddvnb {
namespace {

// The value below which `share` of the values lie (nearest rank); 0 without values.
double Quantile(std::vector<double> values, double share) {
  if (values.empty()) return 0;
  const size_t k = std::min(values.size() - 1, size_t(share * values.size()));
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[k];
}

std::vector<double> Column(const std::vector<StartEvalSummary::Start>& starts, double StartEvalSummary::Start::*field) {
  std::vector<double> column;
  for (const StartEvalSummary::Start& start : starts) column.push_back(start.*field);
  return column;
}

}  // namespace

int StartEvalSummary::Found() const {
  return int(std::count_if(starts.begin(), starts.end(), [](const Start& s) {
    return s.position_error_mm <= kStartFoundMm && s.rotation_error_deg <= kStartFoundDeg;
  }));
}

std::string StartEvalSummary::BriefReport() const {
  const double n = std::max<size_t>(starts.size(), 1);
  const std::vector<double> mm = Column(starts, &Start::position_error_mm),
                            deg = Column(starts, &Start::rotation_error_deg), s = Column(starts, &Start::seconds);
  return Cat("starts: ", Found(), " of ", starts.size(), " found (", 100.0 * Found() / n, " % within ", kStartFoundMm,
             " mm and ", kStartFoundDeg, " deg); position error median ", Quantile(mm, 0.5), " mm, 90 % below ",
             Quantile(mm, 0.9), " mm (along the trachea: median ",
             Quantile(Column(starts, &Start::along_error_mm), 0.5), " mm, > 0 deeper); rotation error median ", Quantile(deg, 0.5), " deg (view ",
             Quantile(Column(starts, &Start::view_error_deg), 0.5), ", roll ",
             Quantile(Column(starts, &Start::roll_error_deg), 0.5), "); time median ",
             Quantile(s, 0.5), " s, most ", s.empty() ? 0.0 : *std::max_element(s.begin(), s.end()), " s");
}

std::string StartEvalSummary::Json() const {
  const std::vector<double> mm = Column(starts, &Start::position_error_mm),
                            deg = Column(starts, &Start::rotation_error_deg), s = Column(starts, &Start::seconds);
  std::string each;
  for (size_t i = 0; i < starts.size(); ++i)
    each += Cat(i ? ",\n    " : "", "{\"position_error_mm\": ", JsonNumber(starts[i].position_error_mm),
                ", \"rotation_error_deg\": ", JsonNumber(starts[i].rotation_error_deg),
                ", \"view_error_deg\": ", JsonNumber(starts[i].view_error_deg),
                ", \"roll_error_deg\": ", JsonNumber(starts[i].roll_error_deg),
                ", \"along_error_mm\": ", JsonNumber(starts[i].along_error_mm),
                ", \"ncc\": ", JsonNumber(starts[i].ncc), ", \"seconds\": ", JsonNumber(starts[i].seconds), "}");
  return Cat("{\n  \"starts\": ", starts.size(), ",\n  \"found\": ", Found(),
             ",\n  \"found_percent\": ", JsonNumber(starts.empty() ? NAN : 100.0 * Found() / starts.size()),
             ",\n  \"found_within_mm\": ", JsonNumber(kStartFoundMm),
             ",\n  \"found_within_deg\": ", JsonNumber(kStartFoundDeg),
             ",\n  \"median_position_error_mm\": ", JsonNumber(Quantile(mm, 0.5)),
             ",\n  \"p90_position_error_mm\": ", JsonNumber(Quantile(mm, 0.9)),
             ",\n  \"median_along_error_mm\": ", JsonNumber(Quantile(Column(starts, &Start::along_error_mm), 0.5)),
             ",\n  \"median_rotation_error_deg\": ", JsonNumber(Quantile(deg, 0.5)),
             ",\n  \"median_view_error_deg\": ", JsonNumber(Quantile(Column(starts, &Start::view_error_deg), 0.5)),
             ",\n  \"median_roll_error_deg\": ", JsonNumber(Quantile(Column(starts, &Start::roll_error_deg), 0.5)),
             ",\n  \"median_seconds\": ", JsonNumber(Quantile(s, 0.5)),
             ",\n  \"max_seconds\": ", JsonNumber(s.empty() ? NAN : *std::max_element(s.begin(), s.end())),
             ",\n  \"each\": [\n    ", each, "\n  ]\n}\n");
}

StartEvalSummary EvaluateStarts(DepthSource& depth, const Trajectory& truth, const AirwayTree& tree,
                                const DepthRenderer& renderer, const cv::Mat1b& mask, const TrackerOptions& options,
                                std::optional<double> start_depth_mm, const std::function<void(int, int)>& on_start) {
  if (int(truth.size()) != depth.Frames())
    throw Error(Cat("start evaluation: ", depth.Frames(), " frames but ", truth.size(), " true poses"));
  StartEvalSummary summary;
  for (int i = 0; i < depth.Frames(); ++i) {
    const auto began = std::chrono::steady_clock::now();
    const RegistrationSummary found =
        StartAtTrachea(tree, depth.Depth(i), depth.DepthCamera(), mask, renderer, options, start_depth_mm);
    StartEvalSummary::Start start;
    start.world_from_cam = found.world_from_cam;
    start.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    const Eigen::Isometry3d& true_pose = truth[i].world_from_cam;
    const Eigen::Vector3d offset = found.world_from_cam.translation() - true_pose.translation();
    start.position_error_mm = offset.norm();
    start.along_error_mm = offset.dot(tree.branches.front().Direction());
    const Eigen::Matrix3d error = true_pose.linear().transpose() * found.world_from_cam.linear();
    start.rotation_error_deg = Eigen::AngleAxisd(error).angle() * 180 / M_PI;
    const ViewAndRoll split = SplitViewAndRoll(error);
    start.view_error_deg = split.view_direction_rad * 180 / M_PI;
    start.roll_error_deg = split.roll_rad * 180 / M_PI;
    start.ncc = found.ncc;
    summary.starts.push_back(start);
    if (on_start) on_start(i + 1, depth.Frames());
  }
  return summary;
}

}  // namespace ddvnb
