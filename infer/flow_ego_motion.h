#pragma once
// Ego-motion from the video frames' texture and a reference depth map: corners of the reference frame are
// followed frame by frame with pyramidal Lucas-Kanade flow, lifted to 3D with the reference depth the tracker
// gives (TrackerOptions::ego_reference_depth: the depth net's, or the airway model rendered at the reference's
// pose), and ref_from_cur is the PnP pose of those 3D points in the current frame (RANSAC, or the last solve's
// inliers where they still hold; then refined on the inliers).
//
// Why beside the paper's depth-only net: inside a tube a depth map hardly changes when the scope moves along the
// axis, so a net fed two depth maps sees forward motion only through the far lumen, which the depth net gets
// short (docs/tuning.md). The wall's texture streams outwards with every millimetre of advance. It needs texture:
// on the faint mottling of the phantom style's silicone most corners fail the forward-backward check within a loop.
// So when too few are left after a solve, new corners of the current frame are added, lifted to 3D with the
// reference depth carried to the current frame at the solved pose; frames that still have too few go on at the
// loop's rate (below).
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/camera.h"
#include "core/frame_store.h"
#include "infer/tracker.h"

namespace ddvnb {

class ConfigReader;

struct FlowEgoMotionOptions {
  int max_corners = 300;
  double corner_quality = 0.01;     // of the strongest corner's score (goodFeaturesToTrack)
  double min_corner_distance_px = 4;
  double max_depth_mm = 60;         // corners deeper than this are not used (the far lumen's depth is short)
  int window_px = 11;               // Lucas-Kanade window side (odd)
  // The texture the flow follows is the grey levels, smoothed by a Gaussian of `presmooth_px` (0: not), less their
  // local plane at the scale `texture_sigma_px` (the shading, which stands still in the image; LocalPlaneFit); both
  // in px of a frame 128 px across, scaled with the depth camera's width. A coded video (H.264, MPEG-4) moves its
  // finest detail less than the scene moved: smoothing that away follows such a video closer, and its frames as
  // rendered less close (`ddvnb-infer ego-eval`, docs/performance.md; configs/lite/track-flow.yaml's choice).
  double presmooth_px = 0;
  double texture_sigma_px = 3;
  double max_forward_backward_px = 0.5;  // a track whose backward flow misses its start by more is dropped
  double reprojection_px = 1.0;     // inlier threshold
  // `held_inliers` > 0: within a loop a frame is solved from the last solve's inliers, followed to it and refined
  // from its pose, where at least that share of the corners near the refined pose (within twice the threshold) are
  // last-solve inliers back within it; RANSAC (200 samples, most of a frame's flow time when the inliers are under
  // half the corners) answers the loop's first frame and the frames where they do not hold. 0 (shipped): RANSAC every frame; 0.5 makes F+R up to 1.5x as fast on patient-style whole procedures
  // (less on the phantom's, where fewer frames hold) and loses more of them (docs/tuning.md).
  double held_inliers = 0;
  int min_inliers = 12;             // fewer: the loop's rate so far, or the fallback's answer (see the class)
  int top_up_below = 100;           // fewer corners followed after a solve: new ones are added (0: never)
  // A PnP answer that moves more than this per frame of the gap is a failed solve, answered like too few inliers.
  double max_step_mm = 3, max_step_deg = 6;
  void Check(const std::string& context = "flow_ego_motion") const;
};

// The `flow` section of a config's `tracker` section, checked; the defaults where it has none.
FlowEgoMotionOptions ReadFlowEgoMotionOptions(const ConfigReader& tracker);

struct FlowEgoMotionStats {
  int estimates = 0, fallbacks = 0;
  int held = 0;  // of the estimates, solved from the last solve's inliers (the rest by RANSAC or a fallback)
  double mean_inliers = 0;
  std::string BriefReport() const;
};

// A reference depth map seen from another frame (0 where nothing lands): each pixel nearer than `max_depth_mm`
// moved by `cur_from_ref` and drawn on the 2x2 pixels around where it lands, the nearest kept (moving forward
// magnifies the wall; up to twice that leaves no holes). What the corners added within a loop are lifted with.
cv::Mat1f DepthCarriedTo(const cv::Mat1f& ref_depth, const Camera& camera, const Eigen::Isometry3d& cur_from_ref,
                         double max_depth_mm);

// At each pixel, the value of the plane fitted to an image around it by least squares (Gaussian weights of
// `sigma_px` out to 3 sigma, pixels inside the image only): away from the border, the Gaussian blur. The texture the
// flow follows is the grey levels less this. Near the border a blur must invent what lies beyond: mirroring brings
// in texture that moves the other way, and repeating the edge bends the vignetting's slope, which stands still in
// the image; either leaves a band that holds the corners near the border back (docs/tuning.md). A plane follows a
// slope to the edge and invents nothing. `inside` (optional, of `size`): the pixels that count, the scope mask; a
// fit near its rim is of the pixels inside it, not of the black beyond (0 where none is near).
class LocalPlaneFit {
 public:
  LocalPlaneFit(cv::Size size, double sigma_px, const cv::Mat1b& inside = cv::Mat1b());
  cv::Mat1f Apply(const cv::Mat1f& image) const;  // Error unless `image` is of the size given
  const cv::Mat1f& Inside() const { return inside_; }  // 1 inside, 0 outside; empty: every pixel

 private:
  cv::Size size_;
  cv::Mat1f inside_;                  // 1 inside, 0 outside; empty: every pixel
  cv::Mat1f kernel0_, kernel1_;       // the Gaussian weights, and times the offset
  cv::Mat1f row0_, row_u_, row_v_;   // per pixel, what the weighted sums of image, image * u, image * v count for
};

class FlowEgoMotion : public EgoMotionSource {
 public:
  // `frames`: the frames the depth maps were made from, at the depth camera's size; a frame a live feed dropped
  // (not in the store) is followed over, from the frame before it to the one after. A frame whose texture gives
  // too few inliers goes on at its loop's rate so far (the motion at the last solve, extrapolated at constant
  // velocity); with no solve yet in the loop, `fallback` (optional; else the identity) answers: a blurred or
  // featureless stretch.
  FlowEgoMotion(std::shared_ptr<const FrameStore> frames, const Camera& depth_camera, cv::Mat1b mask,
                const FlowEgoMotionOptions& options, std::unique_ptr<EgoMotionSource> fallback = nullptr);
  // A recording's frames, all of them.
  FlowEgoMotion(std::vector<cv::Mat3b> frames, const Camera& depth_camera, cv::Mat1b mask,
                const FlowEgoMotionOptions& options, std::unique_ptr<EgoMotionSource> fallback = nullptr);
  // Asks `depth` for the current frame's depth only when the fallback answers.
  Eigen::Isometry3d RefFromCur(int ref_index, const cv::Mat1f& ref_depth, int cur_index, DepthSource& depth) override;
  const FlowEgoMotionStats& Stats() const { return stats_; }

 private:
  // A frame's texture, made when the flow first needs it, so that its cost falls within the frame's ego-motion time,
  // and its image pyramid, built once: each frame is followed into and back out of (four pyramids a frame else).
  const cv::Mat1b& Texture(int index);
  const std::vector<cv::Mat>& Pyramid(int index);
  void StartReference(int ref_index, const cv::Mat1f& ref_depth);
  void FollowTo(int cur_index);
  void TopUp(int cur_index, const Eigen::Isometry3d& cur_from_ref);
  bool Plausible(const Eigen::Isometry3d& cur_from_ref, const std::vector<cv::Point3f>& points, int frames) const;
  bool SolveFromHeld(cv::Mat& rvec, cv::Mat& tvec, std::vector<int>& inliers) const;
  std::vector<int> InliersAt(const cv::Mat& rvec, const cv::Mat& tvec, double threshold_px) const;
  // PnP's correspondences of the followed corners `indices`: their points in the reference, their pixels here.
  void Correspondences(const std::vector<int>& indices, std::vector<cv::Point3f>& object,
                       std::vector<cv::Point2f>& image) const;

  std::shared_ptr<const FrameStore> frames_;
  struct FrameTexture {
    cv::Mat1b texture;            // shading taken out: what the flow follows
    std::vector<cv::Mat> pyramid;  // its Lucas-Kanade pyramid; empty until asked for
  };
  std::map<int, FrameTexture> texture_;  // by frame, made once
  Camera camera_;
  LocalPlaneFit plane_;    // the shading the texture leaves out
  cv::Mat camera_matrix_;  // camera_.K() for OpenCV's PnP
  cv::Mat1b mask_;         // where corners are taken and kept: the scope mask less its rim and the image border
  FlowEgoMotionOptions options_;
  std::unique_ptr<EgoMotionSource> fallback_;
  FlowEgoMotionStats stats_;
  // The reference's corners in 3D (ref frame, mm) and where they are in frame `followed_index_`.
  int ref_index_ = -1, followed_index_ = -1;
  cv::Mat1f ref_depth_;
  std::vector<cv::Point3f> points_in_ref_;
  std::vector<cv::Point2f> pixels_;
  std::vector<uchar> held_;  // per corner: an inlier of the last solve (or added at it)
  cv::Mat rvec_, tvec_;  // the last cur_from_ref, the next solve's starting point
  int solved_frames_ = 0;  // frames from the reference to the last solve in this loop (0: none yet)
};

}  // namespace ddvnb
