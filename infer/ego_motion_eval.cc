#include "infer/ego_motion_eval.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.h"
#include "core/json_number.h"
#include "core/se3.h"

namespace ddvnb {
namespace {

double Median(std::vector<double> values) {
  if (values.empty()) return 0;
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

}  // namespace

cv::Mat1f NoDepthSource::Depth(int index) {
  throw Error(Cat("ego-motion evaluation: the source asked for the depth of frame ", index, ", which it has none of"));
}

std::string EgoMotionEvalSummary::BriefReport() const {
  return Cat("ego-motion: ", loops, " loops, error ", error_mm, " mm over ", motion_mm, " mm of motion (",
             motion_mm > 0 ? error_mm / motion_mm : 0.0, "), median relative error ", median_relative_error,
             ", median along the motion ", median_along, ", rotation error ", mean_rotation_error_deg, " deg");
}

std::string EgoMotionEvalSummary::Json() const {
  return Cat("{\n  \"loops\": ", loops, ",\n  \"motion_mm\": ", JsonNumber(motion_mm),
             ",\n  \"error_mm\": ", JsonNumber(error_mm),
             ",\n  \"error_over_motion\": ", JsonNumber(motion_mm > 0 ? error_mm / motion_mm : NAN),
             ",\n  \"median_relative_error\": ", JsonNumber(median_relative_error),
             ",\n  \"median_along\": ", JsonNumber(median_along),
             ",\n  \"mean_rotation_error_deg\": ", JsonNumber(mean_rotation_error_deg), "\n}\n");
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
    ++summary.loops;
    summary.motion_mm += t.norm();
    summary.error_mm += error_mm;
    relative.push_back(error_mm / t.norm());
    along.push_back(estimate.translation().dot(t) / t.squaredNorm());
    rotation_deg += Eigen::AngleAxisd((true_ref_from_cur.inverse() * estimate).linear()).angle() * 180 / M_PI;
  }
  summary.median_relative_error = Median(relative);
  summary.median_along = Median(along);
  summary.mean_rotation_error_deg = summary.loops > 0 ? rotation_deg / summary.loops : 0;
  return summary;
}

}  // namespace ddvnb
