#include "infer/flow_ego_motion.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "core/config.h"
#include "core/error.h"
#include "core/se3.h"

namespace ddvnb {
namespace {

Eigen::Isometry3d IsometryOf(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat rotation;
  cv::Rodrigues(rvec, rotation);
  Eigen::Matrix3d linear;
  Eigen::Vector3d translation;
  cv::cv2eigen(rotation, linear);
  cv::cv2eigen(tvec, translation);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = linear;
  pose.translation() = translation;
  return pose;
}

// Gaussian weights of offsets -3 sigma .. 3 sigma times offset^power, as a column for sepFilter2D.
cv::Mat1f OffsetKernel(double sigma_px, int power) {
  const int radius = int(std::ceil(3 * sigma_px));
  cv::Mat1f kernel(2 * radius + 1, 1);
  for (int i = -radius; i <= radius; ++i)
    kernel(i + radius) = float(std::pow(i, power) * std::exp(-i * i / (2 * sigma_px * sigma_px)));
  return kernel;
}

// The sum over the pixels inside of the weight times `values` at offset (u, v) from each pixel, u and v raised to the
// kernels' powers (the outside counts as 0).
cv::Mat1f WeightedSum(const cv::Mat1f& values, const cv::Mat1f& along_u, const cv::Mat1f& along_v) {
  cv::Mat1f out;
  cv::sepFilter2D(values, out, CV_32F, along_u, along_v, cv::Point(-1, -1), 0, cv::BORDER_CONSTANT);
  return out;
}

const FlowEgoMotionOptions& Checked(const FlowEgoMotionOptions& options) {
  options.Check();
  return options;
}

// The options' scales are in px of a frame 128 px across (the lite nets').
double AtWidth(double px_at_128, int width) { return px_at_128 * width / 128; }

// The frame's texture with the shading taken out: the light travels with the scope, so its falloff and the
// vignetting stand still in the image while the wall's texture streams past, and flow on raw grey levels is held
// back by them. Grey (smoothed by `presmooth_px`) minus its local plane, divided by the local contrast (the
// auto-gain changes frame to frame); both of the pixels inside the scope mask (the plane fit's), and outside it a
// flat grey. The mask's rim stands still too, and it is the strongest edge in the frame: left in, it holds back the corners
// near it, whose flow (outward as the scope advances) is the largest.
cv::Mat1b TextureOf(const cv::Mat3b& frame, const LocalPlaneFit& plane, const FlowEgoMotionOptions& options) {
  const double presmooth_px = AtWidth(options.presmooth_px, frame.cols);
  cv::Mat gray_8bit;
  cv::cvtColor(frame, gray_8bit, cv::COLOR_BGR2GRAY);
  cv::Mat1f gray;
  gray_8bit.convertTo(gray, CV_32F);
  const cv::Mat1f& weight = plane.Inside();
  const bool whole = weight.empty();
  // A blur of the pixels inside alone: of the image times the mask, over the blurred mask.
  const auto blur_inside = [&](const cv::Mat1f& image, double sigma_px) {
    cv::Mat1f blurred, norm;
    cv::GaussianBlur(whole ? image : image.mul(weight), blurred, cv::Size(), sigma_px, 0, cv::BORDER_REPLICATE);
    if (whole) return blurred;
    cv::GaussianBlur(weight, norm, cv::Size(), sigma_px, 0, cv::BORDER_REPLICATE);
    return cv::Mat1f(blurred / (norm + 1e-6f));
  };
  if (presmooth_px > 0) gray = blur_inside(gray, presmooth_px);
  cv::Mat1f detail = gray - plane.Apply(gray);
  if (!whole) detail = detail.mul(weight);
  const cv::Mat1f contrast = blur_inside(cv::abs(detail), 2 * AtWidth(options.texture_sigma_px, frame.cols));
  cv::Mat1b texture;
  cv::Mat1f(detail / (contrast + 1.0f)).convertTo(texture, CV_8U, 40, 128);
  if (!whole) texture.setTo(128, weight == 0);
  return texture;
}

// Lucas-Kanade's pyramid levels above the image.
constexpr int kPyramidLevels = 3;

// Every image the flow is given is at the depth camera's size: the corners' pixels and the depth index one grid.
void CheckDepthCameraSize(const cv::Mat& image, const Camera& camera, const std::string& what) {
  if (image.cols != camera.width || image.rows != camera.height)
    throw Error(Cat("flow ego-motion: ", what, " is ", image.cols, "x", image.rows, " but the depth camera is ",
                    camera.width, "x", camera.height));
}

// What the texture is made of: the scope mask where it hides part of the frame, else none (every pixel).
cv::Mat1b TextureSupport(const cv::Mat1b& mask, const Camera& camera) {
  if (mask.empty()) return mask;
  CheckDepthCameraSize(mask, camera, "mask");
  return cv::countNonZero(mask) == int(mask.total()) ? cv::Mat1b() : mask;
}

// A recording's frames, each checked against the camera now rather than when the flow reaches it.
std::shared_ptr<const FrameStore> RecordingOfSize(std::vector<cv::Mat3b> frames, const Camera& camera) {
  for (size_t i = 0; i < frames.size(); ++i) CheckDepthCameraSize(frames[i], camera, Cat("frame ", i));
  return std::make_shared<RecordedFrames>(std::move(frames));
}

}  // namespace

LocalPlaneFit::LocalPlaneFit(cv::Size size, double sigma_px, const cv::Mat1b& inside)
    : size_(size), kernel0_(OffsetKernel(sigma_px, 0)), kernel1_(OffsetKernel(sigma_px, 1)) {
  if (!inside.empty()) {
    if (inside.size() != size)
      throw Error(Cat("local plane fit: the mask is ", inside.cols, "x", inside.rows, " but the fit is for ",
                      size.width, "x", size.height));
    cv::Mat1b(inside > 0).convertTo(inside_, CV_32F, 1.0 / 255);
  }
  // The plane's value at the pixel is the first row of the inverse of the weighted normal matrix of (1, u, v) times
  // the weighted sums of the image times (1, u, v); the matrix depends on where the pixel is, not on the image.
  const cv::Mat1f ones = inside_.empty() ? cv::Mat1f(size, 1.0f) : inside_, kernel2 = OffsetKernel(sigma_px, 2);
  const cv::Mat1f w = WeightedSum(ones, kernel0_, kernel0_), wu = WeightedSum(ones, kernel1_, kernel0_),
                  wv = WeightedSum(ones, kernel0_, kernel1_), wuu = WeightedSum(ones, kernel2, kernel0_),
                  wuv = WeightedSum(ones, kernel1_, kernel1_), wvv = WeightedSum(ones, kernel0_, kernel2);
  for (cv::Mat1f* row : {&row0_, &row_u_, &row_v_}) row->create(size);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      Eigen::Matrix3d normal;
      normal << w(y, x), wu(y, x), wv(y, x), wu(y, x), wuu(y, x), wuv(y, x), wv(y, x), wuv(y, x), wvv(y, x);
      // Far outside the mask nothing is fitted; where the pixels inside are too few or in a line to fix a slope
      // (a sliver of the mask), their weighted mean.
      Eigen::Vector3d first_row = Eigen::Vector3d::Zero();
      if (w(y, x) > 1e-3) {
        const double scale = w(y, x) * sigma_px * sigma_px;
        if (std::abs(normal.determinant()) > 1e-6 * w(y, x) * scale * scale)
          first_row = normal.inverse().row(0);
        else
          first_row(0) = 1 / w(y, x);
      }
      row0_(y, x) = float(first_row(0)), row_u_(y, x) = float(first_row(1)), row_v_(y, x) = float(first_row(2));
    }
}

cv::Mat1f LocalPlaneFit::Apply(const cv::Mat1f& image) const {
  if (image.size() != size_)
    throw Error(Cat("local plane fit: image is ", image.cols, "x", image.rows, " but the fit is for ", size_.width,
                    "x", size_.height));
  const cv::Mat1f counted = inside_.empty() ? image : image.mul(inside_);
  return row0_.mul(WeightedSum(counted, kernel0_, kernel0_)) + row_u_.mul(WeightedSum(counted, kernel1_, kernel0_)) +
         row_v_.mul(WeightedSum(counted, kernel0_, kernel1_));
}

cv::Mat1f DepthCarriedTo(const cv::Mat1f& ref_depth, const Camera& camera, const Eigen::Isometry3d& cur_from_ref,
                         double max_depth_mm) {
  cv::Mat1f carried(ref_depth.size(), std::numeric_limits<float>::infinity());
  for (int v = 0; v < ref_depth.rows; ++v) {
    for (int u = 0; u < ref_depth.cols; ++u) {
      const float z = ref_depth(v, u);
      if (!(z > 0) || z > max_depth_mm) continue;
      const Eigen::Vector3d point = cur_from_ref * camera.BackProject({double(u), double(v)}, z);
      if (point.z() <= 0) continue;
      const Eigen::Vector2d pixel = camera.Project(point);
      const int u0 = int(std::floor(pixel.x())), v0 = int(std::floor(pixel.y()));
      for (int dv = 0; dv <= 1; ++dv)
        for (int du = 0; du <= 1; ++du)
          if (u0 + du >= 0 && u0 + du < carried.cols && v0 + dv >= 0 && v0 + dv < carried.rows)
            carried(v0 + dv, u0 + du) = std::min(carried(v0 + dv, u0 + du), float(point.z()));
    }
  }
  carried.setTo(0, carried == std::numeric_limits<float>::infinity());
  return carried;
}

void FlowEgoMotionOptions::Check(const std::string& context) const {
  CheckOption(max_corners >= 8, context, "max_corners", "must be >= 8", max_corners);
  CheckOption(corner_quality > 0 && corner_quality < 1, context, "corner_quality", "must be in (0, 1)", corner_quality);
  CheckOption(min_corner_distance_px >= 1, context, "min_corner_distance_px", "must be >= 1", min_corner_distance_px);
  CheckOption(max_depth_mm > 0, context, "max_depth_mm", "must be > 0", max_depth_mm);
  CheckOption(window_px >= 5 && window_px % 2 == 1, context, "window_px", "must be odd and >= 5", window_px);
  CheckOption(presmooth_px >= 0 && presmooth_px <= 10, context, "presmooth_px", "must be in [0, 10]", presmooth_px);
  CheckOption(texture_sigma_px >= 1 && texture_sigma_px <= 20, context, "texture_sigma_px", "must be in [1, 20]",
              texture_sigma_px);
  CheckOption(max_forward_backward_px > 0, context, "max_forward_backward_px", "must be > 0", max_forward_backward_px);
  CheckOption(reprojection_px > 0, context, "reprojection_px", "must be > 0", reprojection_px);
  CheckOption(held_inliers >= 0 && held_inliers <= 1, context, "held_inliers", "must be in [0, 1]", held_inliers);
  CheckOption(min_inliers >= 6, context, "min_inliers", "must be >= 6", min_inliers);
  CheckOption(top_up_below >= 0 && top_up_below <= max_corners, context, "top_up_below", "must be in [0, max_corners]",
              top_up_below);
  CheckOption(max_step_mm > 0, context, "max_step_mm", "must be > 0", max_step_mm);
  CheckOption(max_step_deg > 0, context, "max_step_deg", "must be > 0", max_step_deg);
}

FlowEgoMotionOptions ReadFlowEgoMotionOptions(const ConfigReader& tracker) {
  FlowEgoMotionOptions o;
  if (!tracker.Has("flow")) return o;
  const ConfigReader s = tracker.Section("flow");
  o.max_corners = s.Get<int>("max_corners", o.max_corners);
  o.corner_quality = s.Get<double>("corner_quality", o.corner_quality);
  o.min_corner_distance_px = s.Get<double>("min_corner_distance_px", o.min_corner_distance_px);
  o.max_depth_mm = s.Get<double>("max_depth_mm", o.max_depth_mm);
  o.window_px = s.Get<int>("window_px", o.window_px);
  o.presmooth_px = s.Get<double>("presmooth_px", o.presmooth_px);
  o.texture_sigma_px = s.Get<double>("texture_sigma_px", o.texture_sigma_px);
  o.max_forward_backward_px = s.Get<double>("max_forward_backward_px", o.max_forward_backward_px);
  o.reprojection_px = s.Get<double>("reprojection_px", o.reprojection_px);
  o.held_inliers = s.Get<double>("held_inliers", o.held_inliers);
  o.min_inliers = s.Get<int>("min_inliers", o.min_inliers);
  o.top_up_below = s.Get<int>("top_up_below", o.top_up_below);
  o.max_step_mm = s.Get<double>("max_step_mm", o.max_step_mm);
  o.max_step_deg = s.Get<double>("max_step_deg", o.max_step_deg);
  o.Check(s.source());
  return o;
}

std::string FlowEgoMotionStats::BriefReport() const {
  const std::string held_part = held > 0 ? Cat(" (", held, " from the last solve's inliers)") : "";
  return Cat("flow ego-motion: ", estimates, " estimates", held_part, ", ", fallbacks, " without enough texture, ",
             mean_inliers, " inliers on average");
}

FlowEgoMotion::FlowEgoMotion(std::vector<cv::Mat3b> frames, const Camera& depth_camera, cv::Mat1b mask,
                             const FlowEgoMotionOptions& options, std::unique_ptr<EgoMotionSource> fallback)
    : FlowEgoMotion(RecordingOfSize(std::move(frames), depth_camera), depth_camera, std::move(mask), options,
                    std::move(fallback)) {}

FlowEgoMotion::FlowEgoMotion(std::shared_ptr<const FrameStore> frames, const Camera& depth_camera, cv::Mat1b mask,
                             const FlowEgoMotionOptions& options, std::unique_ptr<EgoMotionSource> fallback)
    : frames_(std::move(frames)),
      camera_(depth_camera),
      plane_(cv::Size(depth_camera.width, depth_camera.height),
             AtWidth(Checked(options).texture_sigma_px, depth_camera.width), TextureSupport(mask, depth_camera)),
      options_(options),
      fallback_(std::move(fallback)) {
  cv::eigen2cv(camera_.K(), camera_matrix_);
  // Corners on the scope mask's rim or the image border are the edge, not texture.
  cv::Mat1b inside = mask.empty() ? cv::Mat1b(camera_.height, camera_.width, uchar(255)) : mask.clone();
  cv::rectangle(inside, cv::Rect(0, 0, inside.cols, inside.rows), cv::Scalar(0), 1);
  cv::erode(inside, mask_, cv::Mat(), cv::Point(-1, -1), 3);
}

const cv::Mat1b& FlowEgoMotion::Texture(int index) {
  cv::Mat1b& texture = texture_[index].texture;
  if (texture.empty()) {
    const cv::Mat3b frame = frames_->Frame(index);
    CheckDepthCameraSize(frame, camera_, Cat("frame ", index));
    texture = TextureOf(frame, plane_, options_);
  }
  return texture;
}

const std::vector<cv::Mat>& FlowEgoMotion::Pyramid(int index) {
  const cv::Mat1b& texture = Texture(index);
  std::vector<cv::Mat>& pyramid = texture_[index].pyramid;
  // As calcOpticalFlowPyrLK builds it from an image (no derivatives: it computes those per level itself).
  if (pyramid.empty())
    cv::buildOpticalFlowPyramid(texture, pyramid, cv::Size(options_.window_px, options_.window_px), kPyramidLevels,
                                false);
  return pyramid;
}

void FlowEgoMotion::StartReference(int ref_index, const cv::Mat1f& ref_depth) {
  CheckDepthCameraSize(ref_depth, camera_, "depth");
  std::vector<cv::Point2f> corners;
  cv::goodFeaturesToTrack(Texture(ref_index), corners, options_.max_corners, options_.corner_quality,
                          options_.min_corner_distance_px, mask_);
  points_in_ref_.clear();
  pixels_.clear();
  for (const cv::Point2f& corner : corners) {
    const float z = ref_depth(cvRound(corner.y), cvRound(corner.x));
    if (!(z > 0) || z > options_.max_depth_mm) continue;
    const Eigen::Vector3d point = camera_.BackProject({corner.x, corner.y}, z);
    points_in_ref_.emplace_back(point.x(), point.y(), point.z());
    pixels_.push_back(corner);
  }
  held_.assign(pixels_.size(), 0);
  ref_depth_ = ref_depth;
  ref_index_ = followed_index_ = ref_index;
  solved_frames_ = 0;
  rvec_ = cv::Mat::zeros(3, 1, CV_64F);
  tvec_ = cv::Mat::zeros(3, 1, CV_64F);
}

void FlowEgoMotion::FollowTo(int cur_index) {
  const cv::Size window(options_.window_px, options_.window_px);
  int last = followed_index_;
  for (int k = followed_index_ + 1; k <= cur_index && !pixels_.empty(); ++k) {
    if (k < cur_index && !frames_->Has(k)) continue;  // dropped from a live feed: followed over, from `last`
    std::vector<cv::Point2f> forward, backward;
    std::vector<uchar> forward_ok, backward_ok;
    std::vector<float> error;
    const std::vector<cv::Mat> &before = Pyramid(last), &after = Pyramid(k);
    cv::calcOpticalFlowPyrLK(before, after, pixels_, forward, forward_ok, error, window, kPyramidLevels);
    cv::calcOpticalFlowPyrLK(after, before, forward, backward, backward_ok, error, window, kPyramidLevels);
    size_t kept = 0;
    for (size_t j = 0; j < pixels_.size(); ++j) {
      const cv::Point2f& p = forward[j];
      const bool in_view = p.x >= 0 && p.y >= 0 && p.x <= camera_.width - 1 && p.y <= camera_.height - 1 &&
                           mask_(cvRound(p.y), cvRound(p.x));
      if (!forward_ok[j] || !backward_ok[j] || !in_view ||
          cv::norm(backward[j] - pixels_[j]) > options_.max_forward_backward_px)
        continue;
      points_in_ref_[kept] = points_in_ref_[j];
      held_[kept] = held_[j];
      pixels_[kept++] = p;
    }
    points_in_ref_.resize(kept);
    held_.resize(kept);
    pixels_.resize(kept);
    last = k;
  }
  followed_index_ = cur_index;
  // A live feed's frames go once passed; their textures with them.
  for (auto it = texture_.begin(); it != texture_.end() && it->first < followed_index_;)
    it = frames_->Has(it->first) ? std::next(it) : texture_.erase(it);
}

void FlowEgoMotion::TopUp(int cur_index, const Eigen::Isometry3d& cur_from_ref) {
  cv::Mat1b free = mask_.clone();  // not within the corner distance of one followed already
  for (const cv::Point2f& pixel : pixels_)
    cv::circle(free, cv::Point(cvRound(pixel.x), cvRound(pixel.y)), cvRound(options_.min_corner_distance_px),
               cv::Scalar(0), cv::FILLED);
  std::vector<cv::Point2f> corners;
  cv::goodFeaturesToTrack(Texture(cur_index), corners, options_.max_corners - static_cast<int>(pixels_.size()),
                          options_.corner_quality, options_.min_corner_distance_px, free);
  const cv::Mat1f depth = DepthCarriedTo(ref_depth_, camera_, cur_from_ref, options_.max_depth_mm);
  const Eigen::Isometry3d ref_from_cur = cur_from_ref.inverse();
  for (const cv::Point2f& corner : corners) {
    const float z = depth(cvRound(corner.y), cvRound(corner.x));
    if (!(z > 0)) continue;
    const Eigen::Vector3d point = ref_from_cur * camera_.BackProject({corner.x, corner.y}, z);
    points_in_ref_.emplace_back(point.x(), point.y(), point.z());
    pixels_.push_back(corner);
    held_.push_back(1);  // lifted at the solve's pose: one of its inliers
  }
}

// PnP can land on a mirror solution (points behind the camera, a half turn) or diverge when the inliers are few
// or nearly coplanar; a scope does not move that far between frames.
bool FlowEgoMotion::Plausible(const Eigen::Isometry3d& cur_from_ref, const std::vector<cv::Point3f>& points,
                              int frames) const {
  if (!IsValidPose(cur_from_ref, 1e-6)) return false;  // a diverged refinement gives NaN
  const double angle_deg = Eigen::AngleAxisd(cur_from_ref.linear()).angle() * 180 / M_PI;
  if (cur_from_ref.translation().norm() > options_.max_step_mm * frames || angle_deg > options_.max_step_deg * frames)
    return false;
  for (const cv::Point3f& p : points)
    if ((cur_from_ref * Eigen::Vector3d(p.x, p.y, p.z)).z() <= 0) return false;
  return true;
}

std::vector<int> FlowEgoMotion::InliersAt(const cv::Mat& rvec, const cv::Mat& tvec, double threshold_px) const {
  std::vector<cv::Point2f> projected;
  cv::projectPoints(points_in_ref_, rvec, tvec, camera_matrix_, cv::noArray(), projected);
  std::vector<int> inliers;
  for (size_t j = 0; j < projected.size(); ++j)
    if (cv::norm(projected[j] - pixels_[j]) <= threshold_px) inliers.push_back(static_cast<int>(j));
  return inliers;
}

void FlowEgoMotion::Correspondences(const std::vector<int>& indices, std::vector<cv::Point3f>& object,
                                    std::vector<cv::Point2f>& image) const {
  object.clear();
  image.clear();
  for (int j : indices) object.push_back(points_in_ref_[j]), image.push_back(pixels_[j]);
}

// The last solve's inliers, followed to this frame, refined from its pose; refined again on the corners within twice
// the threshold there (those that followed the flow astray pulled the first refinement off). The consensus holds
// when at least `held_inliers` of those near corners are last-solve inliers back within the threshold: what RANSAC's
// samples would find again, at the cost of two refinements.
bool FlowEgoMotion::SolveFromHeld(cv::Mat& rvec, cv::Mat& tvec, std::vector<int>& inliers) const {
  std::vector<int> held;
  for (size_t j = 0; j < held_.size(); ++j)
    if (held_[j]) held.push_back(static_cast<int>(j));
  if (static_cast<int>(held.size()) < options_.min_inliers) return false;
  std::vector<cv::Point3f> object;
  std::vector<cv::Point2f> image;
  Correspondences(held, object, image);
  cv::solvePnPRefineLM(object, image, camera_matrix_, cv::noArray(), rvec, tvec);
  const std::vector<int> near = InliersAt(rvec, tvec, 2 * options_.reprojection_px);
  if (static_cast<int>(near.size()) < options_.min_inliers) return false;
  Correspondences(near, object, image);
  cv::solvePnPRefineLM(object, image, camera_matrix_, cv::noArray(), rvec, tvec);
  inliers = InliersAt(rvec, tvec, options_.reprojection_px);
  const auto still_held = std::count_if(inliers.begin(), inliers.end(), [&](int j) { return held_[j] != 0; });
  return static_cast<int>(inliers.size()) >= options_.min_inliers &&
         still_held >= options_.held_inliers * double(near.size());
}

Eigen::Isometry3d FlowEgoMotion::RefFromCur(int ref_index, const cv::Mat1f& ref_depth, int cur_index,
                                            DepthSource& depth) {
  if (ref_index < 0 || cur_index < ref_index || !frames_->Has(cur_index))
    throw Error(Cat("flow ego-motion: frames ", ref_index, " -> ", cur_index, " of ", frames_->Count()));
  if (ref_index != ref_index_ || cur_index < followed_index_) StartReference(ref_index, ref_depth);
  FollowTo(cur_index);
  ++stats_.estimates;
  std::vector<int> inliers;
  Eigen::Isometry3d cur_from_ref;  // of this frame's solve
  bool solved = false;
  // The cheapest first: within a loop, the last solve's inliers where they hold; else RANSAC from the last solve
  // (the motion so far), and where that lands on a mirror solution (seen on the first frame of a loop, whose flow is
  // a pixel or less), from EPnP's closed form without a guess.
  enum class Start { kHeldInliers, kLastSolve, kClosedForm };
  for (const Start start : {Start::kHeldInliers, Start::kLastSolve, Start::kClosedForm}) {
    if (solved || static_cast<int>(pixels_.size()) < options_.min_inliers) break;
    cv::Mat rvec = rvec_.clone(), tvec = tvec_.clone();
    if (start == Start::kHeldInliers) {
      if (solved_frames_ == 0 || options_.held_inliers == 0 || !SolveFromHeld(rvec, tvec, inliers)) continue;
    } else if (!cv::solvePnPRansac(points_in_ref_, pixels_, camera_matrix_, cv::noArray(), rvec, tvec,
                                   start == Start::kLastSolve, 200, float(options_.reprojection_px), 0.999, inliers,
                                   start == Start::kLastSolve ? cv::SOLVEPNP_ITERATIVE : cv::SOLVEPNP_EPNP) ||
               static_cast<int>(inliers.size()) < options_.min_inliers) {
      continue;
    }
    std::vector<cv::Point3f> object;
    std::vector<cv::Point2f> image;
    Correspondences(inliers, object, image);
    cv::solvePnPRefineLM(object, image, camera_matrix_, cv::noArray(), rvec, tvec);
    cur_from_ref = IsometryOf(rvec, tvec);
    solved = Plausible(cur_from_ref, object, cur_index - ref_index);
    if (solved) {
      if (start == Start::kHeldInliers) ++stats_.held;
      rvec_ = rvec, tvec_ = tvec;
      held_.assign(pixels_.size(), 0);
      for (int j : inliers) held_[j] = 1;
      if (static_cast<int>(pixels_.size()) < options_.top_up_below) TopUp(cur_index, cur_from_ref);
    }
  }
  if (!solved) {
    ++stats_.fallbacks;
    // A failed frame inside a loop goes on at the loop's rate so far: the scope moves smoothly over a loop, and
    // holding the last solve lost those frames' advance (25-33 mm along the axis over 300 frames on two
    // phantom-style airways, whose corners die out late in a loop). A loop with no solve yet asks the fallback.
    if (solved_frames_ > 0)
      return InterpolatePose(Eigen::Isometry3d::Identity(), IsometryOf(rvec_, tvec_).inverse(),
                             double(cur_index - ref_index) / solved_frames_);
    if (!fallback_) return Eigen::Isometry3d::Identity();
    return fallback_->RefFromCur(ref_index, ref_depth, cur_index, depth);
  }
  solved_frames_ = cur_index - ref_index;
  stats_.mean_inliers += (inliers.size() - stats_.mean_inliers) / (stats_.estimates - stats_.fallbacks);
  return cur_from_ref.inverse();
}

}  // namespace ddvnb
