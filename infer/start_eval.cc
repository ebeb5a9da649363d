#include "infer/start_eval.h"

#include <algorithm>
#include <chrono>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/json_text.h"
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

// The medians (and a few more figures) over the starts that the report and the JSON give.
struct Figures {
  double position_mm = 0, position_p90_mm = 0, along_mm = 0, rotation_deg = 0, view_deg = 0, roll_deg = 0;
  double seconds = 0, max_seconds = 0;
};

Figures FiguresOf(const std::vector<StartEvalSummary::Start>& starts) {
  const auto quantile = [&](double StartEvalSummary::Start::*field, double share) {
    std::vector<double> column;
    for (const StartEvalSummary::Start& start : starts) column.push_back(start.*field);
    return Quantile(column, share);
  };
  using Start = StartEvalSummary::Start;
  return {quantile(&Start::position_error_mm, 0.5), quantile(&Start::position_error_mm, 0.9),
          quantile(&Start::along_error_mm, 0.5),    quantile(&Start::rotation_error_deg, 0.5),
          quantile(&Start::view_error_deg, 0.5),    quantile(&Start::roll_error_deg, 0.5),
          quantile(&Start::seconds, 0.5),           quantile(&Start::seconds, 1.0)};
}

}  // namespace

int StartEvalSummary::Found() const {
  return int(std::count_if(starts.begin(), starts.end(), [](const Start& s) {
    return s.position_error_mm <= kStartFoundMm && s.rotation_error_deg <= kStartFoundDeg;
  }));
}

int StartEvalSummary::RingsSeen() const {
  return int(std::count_if(starts.begin(), starts.end(), [](const Start& s) { return s.rings_seen; }));
}

std::string StartEvalSummary::BriefReport() const {
  const Figures f = FiguresOf(starts);
  return Cat("starts: ", Found(), " of ", starts.size(), " found (",
             100.0 * Found() / std::max<size_t>(starts.size(), 1), " % within ", kStartFoundMm, " mm and ",
             kStartFoundDeg, " deg); position error median ", f.position_mm, " mm, 90 % below ", f.position_p90_mm,
             " mm (along the trachea: median ", f.along_mm, " mm, > 0 deeper); rotation error median ", f.rotation_deg,
             " deg (view ", f.view_deg, ", roll ", f.roll_deg, "); the roll from the rings in ", RingsSeen(),
             "; time median ", f.seconds, " s, most ", f.max_seconds, " s");
}

std::string StartEvalSummary::Json() const {
  const Figures f = FiguresOf(starts);
  nlohmann::ordered_json each = nlohmann::ordered_json::array();
  for (const Start& s : starts)
    each.push_back({{"position_error_mm", s.position_error_mm},
                    {"rotation_error_deg", s.rotation_error_deg},
                    {"view_error_deg", s.view_error_deg},
                    {"roll_error_deg", s.roll_error_deg},
                    {"along_error_mm", s.along_error_mm},
                    {"ncc", s.ncc},
                    {"rings_seen", s.rings_seen},
                    {"seconds", s.seconds}});
  const auto figure = [&](double value) { return starts.empty() ? NAN : value; };  // null: a figure of no starts
  return JsonText({{"starts", starts.size()},
                   {"found", Found()},
                   {"found_percent", figure(100.0 * Found() / std::max<size_t>(starts.size(), 1))},
                   {"rings_seen", RingsSeen()},
                   {"found_within_mm", kStartFoundMm},
                   {"found_within_deg", kStartFoundDeg},
                   {"median_position_error_mm", figure(f.position_mm)},
                   {"p90_position_error_mm", figure(f.position_p90_mm)},
                   {"median_along_error_mm", figure(f.along_mm)},
                   {"median_rotation_error_deg", figure(f.rotation_deg)},
                   {"median_view_error_deg", figure(f.view_deg)},
                   {"median_roll_error_deg", figure(f.roll_deg)},
                   {"median_seconds", figure(f.seconds)},
                   {"max_seconds", figure(f.max_seconds)},
                   {"each", each}});
}

StartEvalSummary EvaluateStarts(DepthSource& depth, const FrameStore& frames, const Trajectory& truth,
                                const AirwayTree& tree, const DepthRenderer& renderer, const cv::Mat1b& mask,
                                const TrackerOptions& options, std::optional<double> start_depth_mm,
                                const std::function<void(int, int)>& on_start) {
  if (int(truth.size()) != depth.Frames())
    throw Error(Cat("start evaluation: ", depth.Frames(), " frames but ", truth.size(), " true poses"));
  if (frames.Count() != depth.Frames())
    throw Error(Cat("start evaluation: ", depth.Frames(), " depth maps but ", frames.Count(), " frames"));
  StartEvalSummary summary;
  for (int i = 0; i < depth.Frames(); ++i) {
    const auto began = std::chrono::steady_clock::now();
    PosteriorWall rings;
    const RegistrationSummary found =
        StartAtTrachea(tree, depth.Depth(i), depth.DepthCamera(), mask, renderer, options, start_depth_mm,
                       frames.Frame(i), &rings);
    StartEvalSummary::Start start;
    start.rings_seen = rings.found;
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
