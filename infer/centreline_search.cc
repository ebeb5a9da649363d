#include "infer/centreline_search.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/depth_metrics.h"
#include "core/error.h"
#include "infer/posterior_wall.h"

namespace ddvnb {

void CentrelineSearchOptions::Check(const std::string& context) const {
  CheckOption(std::isfinite(step_mm) && step_mm > 0, context, "step_mm", "must be > 0", step_mm);
  CheckOption(rolls >= 1 && rolls <= 360, context, "rolls", "must be in [1, 360]", rolls);
  CheckOption(refine >= 1, context, "refine", "must be >= 1", refine);
  CheckOption(hops >= 0 && hops <= 20, context, "hops", "must be in [0, 20]", hops);
  CheckOption(std::isfinite(prior_margin) && prior_margin >= 0, context, "prior_margin", "must be >= 0", prior_margin);
  CheckOption(std::isfinite(position_margin) && position_margin >= 0, context, "position_margin", "must be >= 0",
              position_margin);
  CheckOption(start_roll == "depth" || start_roll == "bottom" || start_roll == "rings", context, "start_roll",
              "must be depth, bottom or rings", start_roll);
  CheckOption(std::isfinite(start_roll_margin) && start_roll_margin >= 0, context, "start_roll_margin",
              "must be >= 0", start_roll_margin);
  CheckOption(start_roll_margin == 0 || start_roll != "depth", context, "start_roll_margin",
              "needs start_roll bottom or rings (depth expects no roll)", start_roll_margin);
  CheckOption(start_roll_margin > 0 || start_roll != "bottom", context, "start_roll_margin",
              "must be > 0 with start_roll bottom", start_roll_margin);
}

std::vector<AxisStretch> TracheaStretch(const AirwayTree& tree, double first_mm, double last_mm) {
  tree.Check("airway");
  return {{0, first_mm, std::min(last_mm, tree.branches[0].AxisLength() - 5)}};
}

std::vector<AxisStretch> StretchesNear(const AirwayTree& tree, const Eigen::Vector3d& point_mm, double radius_mm) {
  std::vector<AxisStretch> stretches;
  for (const Branch& b : tree.branches) {
    // The axis' points within the ball: on each straight piece an interval around the point's projection; their
    // span along the branch.
    const std::vector<CenterlinePoint> axis = b.AxisPoints();
    double from = std::numeric_limits<double>::infinity(), to = -from, arc = 0;
    for (size_t i = 1; i < axis.size(); ++i) {
      const Eigen::Vector3d start = axis[i - 1].position_mm, direction = axis[i].position_mm - start;
      const double length = direction.norm();
      if (length > 0) {
        const Eigen::Vector3d unit = direction / length;
        const double centre = (point_mm - start).dot(unit);
        const double half2 = radius_mm * radius_mm - (point_mm - (start + centre * unit)).squaredNorm();
        const double lo = std::max(0.0, centre - std::sqrt(std::max(half2, 0.0)));
        const double hi = std::min(length, centre + std::sqrt(std::max(half2, 0.0)));
        if (half2 >= 0 && lo <= hi) from = std::min(from, arc + lo), to = std::max(to, arc + hi);
      }
      arc += length;
    }
    if (from <= to) stretches.push_back({b.id, from, to});
  }
  return stretches;
}

RegistrationSummary SearchCentreline(const AirwayTree& tree, const std::vector<AxisStretch>& stretches,
                                     const cv::Mat1f& depth, const Camera& camera, const DepthRenderer& renderer,
                                     const RegistrationOptions& registration, const CentrelineSearchOptions& options,
                                     const cv::Mat1b& mask, const std::optional<Eigen::Isometry3d>& world_from_cam_prior) {
  options.Check();
  const cv::Mat1f target = ClampDepth(depth, registration.z_max_mm);
  const cv::Mat1f compared_target = options.absolute ? cv::Mat1f() : ComparedMap(target, registration.compared);
  // What a pose owes the prior: prior_margin x its angle from it over 180 deg, position_margin x its distance over
  // 10 mm.
  const auto prior_cost = [&](const Eigen::Isometry3d& world_from_cam) {
    if (!world_from_cam_prior) return 0.0;
    const double angle = Eigen::AngleAxisd(world_from_cam_prior->linear().transpose() * world_from_cam.linear()).angle();
    const double distance_mm = (world_from_cam.translation() - world_from_cam_prior->translation()).norm();
    return options.prior_margin * angle / M_PI + options.position_margin * distance_mm / 10.0;
  };
  std::vector<std::pair<double, Eigen::Isometry3d>> scored;
  for (const AxisStretch& stretch : stretches) {
    const Branch& branch = tree.branches.at(stretch.branch);
    // Stretches shorter than a step still get their middle.
    const int positions = std::max(1, int(std::floor((stretch.to_mm - stretch.from_mm) / options.step_mm)) + 1);
    const double first = positions == 1 ? 0.5 * (stretch.from_mm + stretch.to_mm) : stretch.from_mm;
    for (int p = 0; p < positions; ++p) {
      const double arc = first + p * options.step_mm;
      const Eigen::Vector3d axis = branch.AxisDirection(arc);
      const auto across_axis = [&](const Eigen::Vector3d& v) { return Eigen::Vector3d(v - v.dot(axis) * axis); };
      // The first roll is the prior's (its image y axis, made perpendicular to the branch) where it has one.
      Eigen::Vector3d y0 = across_axis(std::abs(axis.y()) < 0.9 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitX());
      if (world_from_cam_prior && across_axis(world_from_cam_prior->linear().col(1)).norm() > 0.1)
        y0 = across_axis(world_from_cam_prior->linear().col(1));
      y0.normalize();
      for (int r = 0; r < options.rolls; ++r) {
        const Eigen::Vector3d y = Eigen::AngleAxisd(2 * M_PI * r / options.rolls, axis) * y0;
        Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
        pose.linear().col(0) = y.cross(axis);
        pose.linear().col(1) = y;
        pose.linear().col(2) = axis;
        pose.translation() = branch.AxisPoint(arc);
        // NCC is blind to a depth offset, which is what a step along a straight tube mostly is; the absolute
        // difference (DD-VNB's depth is scale-aware) tells the candidates along the axis apart.
        const cv::Mat1f clamped = ClampDepth(renderer.RenderDepth(camera, pose), registration.z_max_mm);
        double score = 0;
        if (options.absolute) {
          cv::Mat1f difference = cv::abs(target - clamped);
          const double mean_difference =
              (mask.empty() ? cv::mean(difference)[0] : cv::mean(difference, mask)[0]) / registration.z_max_mm;
          score = MaskedNcc(target, clamped, mask) - mean_difference;
        } else {
          score = MaskedNcc(compared_target, ComparedMap(clamped, registration.compared), mask);
        }
        scored.emplace_back(score - prior_cost(pose), pose);
      }
    }
  }
  if (scored.empty()) throw Error("centreline search: no candidate poses (the stretches are empty)");
  const int keep = std::min<int>(options.refine, scored.size());
  std::partial_sort(scored.begin(), scored.begin() + keep, scored.end(),
                    [](const auto& a, const auto& b) { return a.first > b.first; });
  RegistrationOptions wide = registration;
  wide.max_translation_mm = std::max(wide.max_translation_mm, 10.0);
  wide.max_rotation_deg = std::max(wide.max_rotation_deg, 30.0);
  if (options.absolute) wide.absolute_weight = std::max(wide.absolute_weight, 1.0);
  RegistrationSummary best;
  double best_score = -1e9;
  int evaluations = 0;
  double seconds = 0;
  for (int k = 0; k < keep; ++k) {
    RegistrationSummary candidate = Register(depth, camera, scored[k].second, renderer, wide, mask);
    evaluations += candidate.evaluations;
    seconds += candidate.seconds;
    for (int hop = 0; hop < options.hops && candidate.at_bound; ++hop) {
      candidate = Register(depth, camera, candidate.world_from_cam, renderer, wide, mask);
      evaluations += candidate.evaluations;
      seconds += candidate.seconds;
    }
    const double score = candidate.ncc - prior_cost(candidate.world_from_cam);
    if (score > best_score) {
      best = candidate;
      best_score = score;
    }
  }
  best.evaluations = evaluations + int(scored.size());
  best.seconds = seconds;
  return best;
}

RegistrationSummary InitializeAtTrachea(const AirwayTree& tree, const cv::Mat1f& depth, const Camera& camera,
                                        const DepthRenderer& renderer, const RegistrationOptions& registration,
                                        const CentrelineSearchOptions& options, const cv::Mat1b& mask,
                                        std::optional<double> start_depth_mm,
                                        const std::optional<Eigen::Vector2d>& back_in_image) {
  const std::vector<AxisStretch> trachea = TracheaStretch(tree);
  if (trachea.front().to_mm < trachea.front().from_mm) throw Error("initialisation: the trachea is too short to search");
  if (start_depth_mm && (!std::isfinite(*start_depth_mm) || *start_depth_mm < 0))
    throw Error(Cat("initialisation: the start's depth below the trachea's entry must be >= 0 mm (got ",
                    *start_depth_mm, ")"));
  // The prior: the start's expected place along the trachea (none without start_depth_mm), and its roll where one
  // is expected and the anatomy says where the back is (else its rotation, the identity, ranks nothing).
  const Branch& axis = tree.branches[0];
  const double along_mm = start_depth_mm.value_or(0.5 * (trachea.front().from_mm + trachea.front().to_mm));
  const std::optional<Eigen::Vector3d> posterior = PosteriorDirection(tree);
  std::optional<Eigen::Vector2d> back;
  if (options.start_roll == "bottom") back = Eigen::Vector2d(0, 1);
  if (options.start_roll == "rings") back = back_in_image;
  if (!posterior) back.reset();
  CentrelineSearchOptions prior = options;
  prior.position_margin = start_depth_mm ? kStartPositionMargin : 0;
  prior.prior_margin = back ? options.start_roll_margin : 0;
  Eigen::Isometry3d start = Eigen::Isometry3d::Identity();
  start.translation() = axis.AxisPoint(along_mm);
  if (back) {
    const Eigen::Vector3d z = axis.AxisDirection(along_mm);
    const Eigen::Vector3d y = (*posterior - posterior->dot(z) * z).normalized();
    start.linear().col(0) = y.cross(z);
    start.linear().col(1) = y;
    start.linear().col(2) = z;
    start = TurnedToBack(start, *posterior, *back);
  }
  RegistrationSummary found =
      !start_depth_mm && prior.prior_margin == 0
          ? SearchCentreline(tree, trachea, depth, camera, renderer, registration, options, mask)
          : SearchCentreline(tree, trachea, depth, camera, renderer, registration, prior, mask, start);
  // The rings tell the roll where the depth hardly does: the start is turned to them.
  if (back && options.start_roll == "rings")
    found.world_from_cam = TurnedToBack(found.world_from_cam, *posterior, *back);
  return found;
}

}  // namespace ddvnb
