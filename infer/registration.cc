#include "infer/registration.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include <nlopt.hpp>
#include <opencv2/imgproc.hpp>

#include "core/config.h"
#include "core/depth_metrics.h"
#include "core/error.h"
#include "core/image_io.h"
#include "core/parallel.h"
#include "core/se3.h"

namespace ddvnb {
cv::Mat1f ClampDepth(const cv::Mat1f& depth_mm, double z_max_mm) {
  cv::Mat1f out = cv::min(depth_mm, float(z_max_mm));
  out.setTo(float(z_max_mm), depth_mm <= 0);
  return out;
}

namespace {

nlopt::algorithm Algorithm(const std::string& name) {
  if (name == "bobyqa") return nlopt::LN_BOBYQA;
  if (name == "praxis") return nlopt::LN_PRAXIS;
  return nlopt::LN_NELDERMEAD;
}

}  // namespace

void RegistrationOptions::Check(const std::string& context) const {
  CheckOption(size >= 8 && size <= 512, context, "size", "must be in [8, 512]", size);
  CheckOption(z_max_mm > 0 && z_max_mm < 655.35, context, "z_max_mm", "must be in (0, 655.35)", z_max_mm);
  CheckOption(max_translation_mm > 0, context, "max_translation_mm", "must be > 0", max_translation_mm);
  CheckOption(max_rotation_deg > 0 && max_rotation_deg <= 180, context, "max_rotation_deg", "must be in (0, 180]",
              max_rotation_deg);
  CheckOption(tolerance > 0 && tolerance < 1, context, "tolerance", "must be in (0, 1)", tolerance);
  CheckOption(max_evaluations >= 10, context, "max_evaluations", "must be >= 10", max_evaluations);
  CheckOption(min_ncc >= -1 && min_ncc <= 1, context, "min_ncc", "must be in [-1, 1]", min_ncc);
  CheckOption(absolute_weight >= 0, context, "absolute_weight", "must be >= 0", absolute_weight);
  CheckOption(compared == "depth" || compared == "log_depth", context, "compared", "must be depth or log_depth",
              compared);
  CheckOption(threads >= 1 && threads <= 64, context, "threads", "must be in [1, 64]", threads);
  CheckOption(algorithm == "bobyqa" || algorithm == "praxis" || algorithm == "neldermead", context, "algorithm",
              "must be bobyqa, praxis or neldermead", algorithm);
}

RegistrationOptions ReadRegistrationOptions(const ConfigReader& s) {
  RegistrationOptions o;
  o.size = s.Get<int>("size", o.size);
  o.max_translation_mm = s.Get<double>("max_translation_mm", o.max_translation_mm);
  o.max_rotation_deg = s.Get<double>("max_rotation_deg", o.max_rotation_deg);
  o.tolerance = s.Get<double>("tolerance", o.tolerance);
  o.max_evaluations = s.Get<int>("max_evaluations", o.max_evaluations);
  o.min_ncc = s.Get<double>("min_ncc", o.min_ncc);
  o.algorithm = s.Get<std::string>("algorithm", o.algorithm);
  o.absolute_weight = s.Get<double>("absolute_weight", o.absolute_weight);
  o.compared = s.Get<std::string>("compared", o.compared);
  o.threads = s.Get<int>("threads", o.threads);
  o.Check(s.source());
  return o;
}

std::string RegistrationSummary::BriefReport() const {
  return Cat("registration: NCC ", initial_ncc, " -> ", ncc, " in ", evaluations, " renders, ", seconds * 1e3, " ms",
             converged ? ", converged" : ", NOT converged", at_bound ? " (optimum on the search box)" : "");
}

cv::Mat1f PrepareRegistrationDepth(const cv::Mat1f& depth_mm, const Camera& camera, const RegistrationOptions& options,
                                   Camera* registration_camera) {
  if (depth_mm.cols != camera.width || depth_mm.rows != camera.height)
    throw Error(Cat("registration: depth is ", depth_mm.cols, "x", depth_mm.rows, " but its camera is ", camera.width,
                    "x", camera.height));
  if (registration_camera) *registration_camera = camera.CenterSquare(options.size);
  // Area averaging of the clamped map: registration compares coarse shapes, and "no surface" is z_max already.
  return CenterSquareResize(ClampDepth(depth_mm, options.z_max_mm), options.size, cv::INTER_AREA);
}

RenderComparison::RenderComparison(const cv::Mat1f& target, const cv::Mat1f& compared_target,
                                   const RegistrationOptions& options, const cv::Mat1b& mask)
    : target_(target.isContinuous() ? target : target.clone()),
      compared_target_(compared_target.isContinuous() ? compared_target : compared_target.clone()),
      mask_(mask.isContinuous() ? mask : mask.clone()), z_max_(float(options.z_max_mm)),
      log_(options.compared == "log_depth"), absolute_(options.absolute_weight > 0) {
  if (compared_target.size() != target.size() || (!mask.empty() && mask.size() != target.size()))
    throw Error(Cat("registration: the estimate is ", target.cols, "x", target.rows, ", its compared map ",
                    compared_target.cols, "x", compared_target.rows, ", the mask ", mask.cols, "x", mask.rows));
}

double RenderComparison::Ncc(double* mean_difference) {
  if (rendered_.size() != target_.size())
    throw Error(Cat("registration: a render of ", rendered_.cols, "x", rendered_.rows, " for an estimate of ",
                    target_.cols, "x", target_.rows));
  if (!rendered_.isContinuous()) rendered_ = rendered_.clone();
  // Simple loops the compiler vectorises, each over the map while it is in cache.
  const int n = int(rendered_.total());
  float* r = rendered_.ptr<float>();
  const float z_max = z_max_;
  for (int i = 0; i < n; ++i) r[i] = r[i] <= 0 ? z_max : std::min(r[i], z_max);
  if (mean_difference) *mean_difference = 0;
  if (absolute_ && mean_difference) {
    const float* t = target_.ptr<float>();
    const uchar* m = mask_.empty() ? nullptr : mask_.ptr<uchar>();
    double difference = 0;
    int masked = 0;
    for (int i = 0; i < n; ++i)
      if (!m || m[i]) {
        difference += std::abs(t[i] - r[i]);
        ++masked;
      }
    if (masked) *mean_difference = difference / masked / z_max_;
  }
  if (log_) {
    for (int i = 0; i < n; ++i) r[i] = std::max(r[i], 1.0f);
    cv::log(rendered_, rendered_);
  }
  return MaskedNcc(compared_target_, rendered_, mask_);
}

cv::Mat1f ComparedMap(const cv::Mat1f& clamped_depth_mm, const std::string& compared) {
  if (compared == "depth") return clamped_depth_mm;
  cv::Mat1f out = cv::max(clamped_depth_mm, 1.0f);  // below a millimetre the scope touches the wall
  cv::log(out, out);
  return out;
}

double RenderedNcc(const cv::Mat1f& estimate, const Camera& camera, const Eigen::Isometry3d& world_from_cam,
                   const DepthRenderer& renderer, double z_max_mm, const cv::Mat1b& mask) {
  const cv::Mat1f rendered = ClampDepth(renderer.RenderDepth(camera, world_from_cam), z_max_mm);
  return MaskedNcc(ClampDepth(estimate, z_max_mm), rendered, mask);
}

double AxialSharpness(const cv::Mat1f& estimate, const Camera& camera, const Eigen::Isometry3d& world_from_cam,
                      const DepthRenderer& renderer, const RegistrationOptions& options, double step_mm,
                      const cv::Mat1b& mask) {
  const cv::Mat1f target = ClampDepth(estimate, options.z_max_mm);
  RenderComparison comparison(target, ComparedMap(target, options.compared), options, mask);
  const auto ncc_along_axis = [&](double z_mm) {
    renderer.RenderDepthInto(camera, Eigen::Isometry3d(world_from_cam * Eigen::Translation3d(0, 0, z_mm)),
                             &comparison.rendered(), nullptr);
    return comparison.Ncc(nullptr);
  };
  const double at_pose = ncc_along_axis(0);
  return at_pose - std::max(ncc_along_axis(step_mm), ncc_along_axis(-step_mm));
}

RegistrationSummary Register(const cv::Mat1f& estimate, const Camera& camera,
                             const Eigen::Isometry3d& initial_world_from_cam, const DepthRenderer& renderer,
                             const RegistrationOptions& options, const cv::Mat1b& mask) {
  options.Check();
  if (estimate.cols != camera.width || estimate.rows != camera.height)
    throw Error(Cat("registration: estimate is ", estimate.cols, "x", estimate.rows, ", camera ", camera.width, "x",
                    camera.height));
  if (!IsValidPose(initial_world_from_cam, 1e-6)) throw Error("registration: initial pose is not a finite rigid transform");
  const auto start = std::chrono::steady_clock::now();
  const cv::Mat1f target = ClampDepth(estimate, options.z_max_mm);
  const cv::Mat1f compared_target = ComparedMap(target, options.compared);
  const double rotation_scale = options.max_rotation_deg * M_PI / 180;
  // x in [-1, 1]^6: the perturbation, in the camera frame, as a fraction of the search box.
  const auto pose_of = [&](const std::vector<double>& x) {
    Vector6d delta;
    for (int k = 0; k < 3; ++k) {
      delta[k] = x[k] * options.max_translation_mm;
      delta[k + 3] = x[k + 3] * rotation_scale;
    }
    return Eigen::Isometry3d(initial_world_from_cam * PoseFromVector(delta));
  };
  int evaluations = 0;
  double last_difference = 0;  // mean |target - rendered| / z_max of the latest evaluation
  std::optional<ParallelTeam> team;
  if (options.threads > 1) team.emplace(options.threads);
  RenderComparison comparison(target, compared_target, options, mask);
  const auto ncc_of = [&](const std::vector<double>& x) {
    ++evaluations;
    renderer.RenderDepthInto(camera, pose_of(x), &comparison.rendered(), team ? &*team : nullptr);
    return comparison.Ncc(&last_difference);
  };
  RegistrationSummary summary;
  std::vector<double> x(6, 0.0);

  // PRAXIS draws random search directions from NLopt's generator, seeded from the clock unless set: a fixed seed
  // keeps a registration, and so an offline track, the same from run to run.
  nlopt::srand(1);
  nlopt::opt optimizer(Algorithm(options.algorithm), 6);
  // BOBYQA and Nelder-Mead keep to a box themselves. PRAXIS does not: NLopt answers +inf outside its bounds, which
  // its documentation calls inefficient (the line searches stall on the face). For it the box lives in the
  // objective instead: a point outside is evaluated at its nearest point inside, plus a smooth penalty that
  // grows with the distance, so the minimum stays inside and the slope points back.
  const bool box_in_objective = options.algorithm == "praxis";
  if (!box_in_objective) {
    optimizer.set_lower_bounds(std::vector<double>(6, -1.0));
    optimizer.set_upper_bounds(std::vector<double>(6, 1.0));
  }
  optimizer.set_initial_step(0.15);
  optimizer.set_xtol_abs(options.tolerance);
  optimizer.set_maxeval(options.max_evaluations);
  // Minimise log(1 - NCC + w |difference|): NCC flattens towards 1 near the optimum, the log of the distance
  // from the ideal does not, so the optimiser keeps a usable slope down to sub-millimetre steps.
  double best_ncc = 0, best_cost = std::numeric_limits<double>::infinity();
  std::vector<double> best_x = x, best_asked;  // the best point, and as the optimiser asked for it (outside the box)
  const auto objective = [&](const std::vector<double>& x) {
    // The optimiser starts at the best point so far, the first time and at each restart: it is not rendered again.
    if (x == best_asked) return best_cost;
    std::vector<double> inside = x;
    double outside = 0;
    for (double& xi : inside) {
      const double clamped = std::clamp(xi, -1.0, 1.0);
      outside += (xi - clamped) * (xi - clamped);
      xi = clamped;
    }
    const double ncc = ncc_of(inside);
    const double cost = std::log(std::max(1e-12, 1 - ncc + options.absolute_weight * last_difference)) + 10 * outside;
    if (cost < best_cost) best_cost = cost, best_ncc = ncc, best_x = inside, best_asked = x;
    return cost;
  };
  using Objective = decltype(objective);
  optimizer.set_min_objective(
      [](const std::vector<double>& x, std::vector<double>&, void* data) { return (*static_cast<Objective*>(data))(x); },
      const_cast<void*>(static_cast<const void*>(&objective)));
  nlopt::result result = nlopt::FAILURE;
  objective(x);  // the start: its NCC is the initial one, and it is a candidate
  summary.initial_ncc = best_ncc;
  try {
    // Restarts from the best point with a fresh trust region: model-based optimisers shrink their step fast in
    // the long, narrow valleys where a rotation and a translation trade off; a restart re-opens the step.
    for (int restart = 0; restart < 4 && evaluations < options.max_evaluations; ++restart) {
      const double before = best_cost;
      std::vector<double> start = best_x;
      optimizer.set_maxeval(options.max_evaluations - evaluations);
      optimizer.set_initial_step(restart == 0 ? 0.15 : 0.05);
      double value = 0;
      result = optimizer.optimize(start, value);
      if (before - best_cost < 1e-3) break;
    }
  } catch (const nlopt::roundoff_limited&) {
    result = nlopt::ROUNDOFF_LIMITED;  // x holds the best point found
  } catch (const std::exception& e) {
    throw Error(Cat("registration: optimiser failed (", e.what(), ")"));
  }
  x = best_x;  // the best evaluated point, never worse than the start
  const double best = best_ncc;
  summary.world_from_cam = pose_of(x);
  summary.ncc = best;
  summary.evaluations = evaluations;
  for (double xi : x) summary.at_bound |= std::abs(xi) > 0.98;
  const bool met_tolerance = result == nlopt::XTOL_REACHED || result == nlopt::FTOL_REACHED ||
                             result == nlopt::SUCCESS || result == nlopt::ROUNDOFF_LIMITED;
  summary.converged = met_tolerance && !summary.at_bound && best >= options.min_ncc;
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace ddvnb
