#pragma once
// Where the tracker's depth and ego-motion come from: the true depth of a simulated sequence, or the depth net on
// video frames; the ego-motion net, or (for tests and upper bounds) the true relative poses.
#include <memory>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/frame_preparation.h"
#include "core/frame_store.h"
#include "core/trajectory_io.h"
#include "infer/tracker.h"
#include "nets/pose_net.h"
#include "nets/resnet_generator.h"

namespace ddvnb {


// The true depth maps of a sequence folder (depth/*.png) on the frames' pixels as the nets see them: undistorted,
// centre-cropped and resized to size x size (FramePreparer::PrepareDepth).
class GroundTruthDepthSource : public DepthSource {
 public:
  GroundTruthDepthSource(const std::string& depth_dir, const Camera& camera, int size);
  int Frames() const override { return static_cast<int>(files_.size()); }
  cv::Mat1f Depth(int index) override;
  const Camera& DepthCamera() const override { return preparer_.SquareCamera(); }

 private:
  std::vector<std::string> files_;
  FramePreparer preparer_;
};

// Video frames (a folder of PNGs or a video file), decoded once (a video cannot be re-read at random, and frames
// are small at the net's size) and prepared as every net input is (core/frame_preparation.h).
std::vector<cv::Mat3b> LoadPreparedFrames(const std::string& frames, const FramePreparer& preparer);

// Frames through G_depth: a recording (a folder of PNGs or a video file: undistorted when the camera has
// coefficients, masked, centre-cropped and resized to the net's input, K adjusted), or any store of frames prepared
// so (a live feed's).
class NetworkDepthSource : public DepthSource {
 public:
  NetworkDepthSource(const std::string& frames, const Camera& camera, ResnetGenerator g_depth, int size,
                     double z_max_mm, torch::Device device);
  // `frames` prepared by a FramePreparer of `camera` at `size`.
  NetworkDepthSource(std::shared_ptr<const FrameStore> frames, const Camera& camera, ResnetGenerator g_depth, int size,
                     double z_max_mm, torch::Device device);
  int Frames() const override { return frames_->Count(); }
  cv::Mat1f Depth(int index) override;
  const Camera& DepthCamera() const override { return square_; }
  bool FacesWall(int index) override;  // from the prepared frame, inside the scope mask
  // The depth of a frame prepared as the store's are (one kept aside from a live feed).
  cv::Mat1f DepthOf(const cv::Mat3b& prepared);
  // The preprocessed frame i (BGR, size x size), as the net saw it.
  cv::Mat3b Frame(int index) const { return frames_->Frame(index); }
  const std::shared_ptr<const FrameStore>& Store() const { return frames_; }

 private:
  std::shared_ptr<const FrameStore> frames_;
  Camera square_;
  cv::Mat1b mask_;  // the scope mask at the frames' size; empty: none
  ResnetGenerator g_depth_;
  double z_max_mm_;
  torch::Device device_;
};

// PoseNet(z_ref, z_cur) = ref_from_cur on normalised depth.
class PoseNetEgoMotion : public EgoMotionSource {
 public:
  PoseNetEgoMotion(PoseNet net, double z_max_mm, torch::Device device);
  Eigen::Isometry3d RefFromCur(int, const cv::Mat1f& ref_depth, int cur_index, DepthSource& depth) override;

 private:
  PoseNet net_;
  double z_max_mm_;
  torch::Device device_;
};

// The true relative pose, optionally with a bias per frame of gap (to test drift and its correction).
class OracleEgoMotion : public EgoMotionSource {
 public:
  explicit OracleEgoMotion(Trajectory truth, const Eigen::Isometry3d& bias_per_frame = Eigen::Isometry3d::Identity());
  Eigen::Isometry3d RefFromCur(int ref_index, const cv::Mat1f&, int cur_index, DepthSource&) override;

 private:
  Trajectory truth_;
  Eigen::Isometry3d bias_;
};

}  // namespace ddvnb
