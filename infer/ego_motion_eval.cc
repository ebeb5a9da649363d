#include "infer/ego_motion_eval.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/json_text.h"
#include "core/se3.h"

namespace ddvnb {
namespace {

double Median(std::vector<double> values) {
  if (values.empty()) return 0;
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

// NaN (null in the report) without motion: a share of nothing.
double ErrorOverMotion(double error_mm, double motion_mm) { return motion_mm > 0 ? error_mm / motion_mm : NAN; }

nlohmann::ordered_json DirectionJson(const EgoMotionEvalSummary::Direction& d) {
  return {{"loops", d.loops},
          {"motion_mm", d.motion_mm},
          {"error_mm", d.error_mm},
          {"error_over_motion", ErrorOverMotion(d.error_mm, d.motion_mm)}};
}

}  // namespace

void EgoMotionEvalSummary::Direction::Add(double loop_motion_mm, double loop_error_mm) {
  ++loops;
  motion_mm += loop_motion_mm;
  error_mm += loop_error_mm;
}

cv::Mat1f NoDepthSource::Depth(int index) {
  throw Error(Cat("ego-motion evaluation: the source asked for the depth of frame ", index, ", which it has none of"));
}

std::string EgoMotionEvalSummary::BriefReport() const {
  const auto share = [](double error, double motion) { return motion > 0 ? error / motion : 0.0; };
  return Cat("ego-motion: ", loops, " loops, error ", error_mm, " mm over ", motion_mm, " mm of motion (",
             share(error_mm, motion_mm), "; forwards ", share(forwards.error_mm, forwards.motion_mm), " over ",
             forwards.loops, " loops, backwards ", share(backwards.error_mm, backwards.motion_mm), " over ",
             backwards.loops, "), median relative error ", median_relative_error, ", median along the motion ",
             median_along, ", rotation error ", mean_rotation_error_deg, " deg");
}

std::string EgoMotionEvalSummary::Json() const {
  return JsonText({{"loops", loops},
                   {"motion_mm", motion_mm},
                   {"error_mm", error_mm},
                   {"error_over_motion", ErrorOverMotion(error_mm, motion_mm)},
                   {"median_relative_error", median_relative_error},
                   {"median_along", median_along},
                   {"mean_rotation_error_deg", mean_rotation_error_deg},
                   {"forwards", DirectionJson(forwards)},
                   {"backwards", DirectionJson(backwards)}});
}

EgoMotionEvalSummary EvaluateEgoMotion(EgoMotionSource& ego, DepthSource& depth, const Trajectory& truth, int frames,
                                       const DepthRenderer& renderer, const Camera& depth_camera, int loop_frames,
                                       const std::function<void(int, int)>& on_loop) {
  if (loop_frames < 1) throw Error(Cat("ego-motion evaluation: loops of ", loop_frames, " frames"));
  if (int(truth.size()) != frames)
    throw Error(Cat("ego-motion evaluation: ", frames, " frames but ", truth.size(), " true poses"));
  const int total = (frames - 1) / loop_frames;
  EgoMotionEvalSummary summary;
  std::vector<double> relative, along;
  double rotation_deg = 0;
  for (int loop = 0; loop < total; ++loop) {
    const int ref = loop * loop_frames;
    const cv::Mat1f ref_depth = renderer.RenderDepth(depth_camera, truth[ref].world_from_cam);
    Eigen::Isometry3d estimate = Eigen::Isometry3d::Identity();
    for (int cur = ref + 1; cur <= ref + loop_frames; ++cur) estimate = ego.RefFromCur(ref, ref_depth, cur, depth);
    if (on_loop) on_loop(loop + 1, total);
    const Eigen::Isometry3d true_ref_from_cur =
        RelativePose(truth[ref].world_from_cam, truth[ref + loop_frames].world_from_cam);
    const Eigen::Vector3d t = true_ref_from_cur.translation();
    if (t.norm() < kMinScoredLoopMotionMm) continue;
    const double error_mm = (estimate.translation() - t).norm();
    (t.z() >= 0 ? summary.forwards : summary.backwards).Add(t.norm(), error_mm);
    relative.push_back(error_mm / t.norm());
    along.push_back(estimate.translation().dot(t) / t.squaredNorm());
    rotation_deg += Eigen::AngleAxisd((true_ref_from_cur.inverse() * estimate).linear()).angle() * 180 / M_PI;
  }
  summary.loops = summary.forwards.loops + summary.backwards.loops;
  summary.motion_mm = summary.forwards.motion_mm + summary.backwards.motion_mm;
  summary.error_mm = summary.forwards.error_mm + summary.backwards.error_mm;
  summary.median_relative_error = Median(relative);
  summary.median_along = Median(along);
  summary.mean_rotation_error_deg = summary.loops > 0 ? rotation_deg / summary.loops : 0;
  return summary;
}

}  // namespace ddvnb
