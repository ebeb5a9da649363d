#include "infer/initialisation.h"

#include <algorithm>

#include "core/depth_metrics.h"
#include "core/error.h"

namespace ddvnb {

void InitialisationOptions::Check(const std::string& context) const {
  CheckOption(first_mm >= 0 && last_mm >= first_mm, context, "last_mm", "must be >= first_mm >= 0", last_mm);
  CheckOption(step_mm > 0, context, "step_mm", "must be > 0", step_mm);
  CheckOption(rolls >= 1, context, "rolls", "must be >= 1", rolls);
  CheckOption(refine >= 1, context, "refine", "must be >= 1", refine);
}

RegistrationSummary InitializeAtTrachea(const AirwayTree& tree, const cv::Mat1f& depth, const Camera& camera,
                                        const DepthRenderer& renderer, const RegistrationOptions& registration,
                                        const InitialisationOptions& options) {
  options.Check();
  tree.Check("airway");
  const Branch& trachea = tree.branches[0];
  const Eigen::Vector3d axis = trachea.Direction();
  const Eigen::Vector3d helper = std::abs(axis.y()) < 0.9 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d y0 = (helper - helper.dot(axis) * axis).normalized();
  const cv::Mat1f target = ClampDepth(depth, registration.z_max_mm);
  std::vector<std::pair<double, Eigen::Isometry3d>> scored;
  const double last = std::min(options.last_mm, trachea.Length() - 5);
  for (double s = options.first_mm; s <= last + 1e-9; s += options.step_mm)
    for (int r = 0; r < options.rolls; ++r) {
      const Eigen::Vector3d y = Eigen::AngleAxisd(2 * M_PI * r / options.rolls, axis) * y0;
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.linear().col(0) = y.cross(axis);
      pose.linear().col(1) = y;
      pose.linear().col(2) = axis;
      pose.translation() = trachea.start_mm + s * axis;
      // NCC is blind to a depth offset, which is what a step along a straight trachea mostly is; the absolute
      // difference (DD-VNB's depth is scale-aware) tells the candidates along the axis apart.
      const cv::Mat1f clamped = ClampDepth(renderer.RenderDepth(camera, pose), registration.z_max_mm);
      const double difference = cv::mean(cv::abs(target - clamped))[0] / registration.z_max_mm;
      scored.emplace_back(MaskedNcc(target, clamped) - difference, pose);
    }
  if (scored.empty()) throw Error("initialisation: the trachea is too short to search");
  const int keep = std::min<int>(options.refine, scored.size());
  std::partial_sort(scored.begin(), scored.begin() + keep, scored.end(),
                    [](const auto& a, const auto& b) { return a.first > b.first; });
  RegistrationOptions wide = registration;
  wide.max_translation_mm = std::max(wide.max_translation_mm, 10.0);
  wide.max_rotation_deg = std::max(wide.max_rotation_deg, 30.0);
  wide.absolute_weight = std::max(wide.absolute_weight, 1.0);
  RegistrationSummary best;
  best.ncc = -2;
  for (int k = 0; k < keep; ++k) {
    const RegistrationSummary candidate = Register(depth, camera, scored[k].second, renderer, wide);
    if (candidate.ncc > best.ncc) best = candidate;
  }
  return best;
}

}  // namespace ddvnb
