#include "infer/sources.h"

#include <algorithm>
#include <filesystem>

#include <ATen/Parallel.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "core/error.h"
#include "core/frame_preparation.h"
#include "core/image_io.h"
#include "core/parallel.h"
#include "core/se3.h"
#include "core/stderr_capture.h"
#include "core/video_input.h"
#include "infer/wall_view.h"
#include "nets/depth_encoding.h"
#include "nets/depth_prediction.h"

namespace ddvnb {
namespace fs = std::filesystem;

GroundTruthDepthSource::GroundTruthDepthSource(const std::string& depth_dir, const Camera& camera, int size)
    : files_(ListFrames(depth_dir)), preparer_(camera, size) {}

cv::Mat1f GroundTruthDepthSource::Depth(int index) {
  const std::string& file = files_.at(index);
  return preparer_.PrepareDepth(ReadDepthPng(file), file);
}

std::vector<cv::Mat3b> LoadPreparedFrames(const std::string& frames, const FramePreparer& preparer) {
  std::vector<cv::Mat3b> images;
  if (fs::is_directory(frames)) {
    // Files decode independently: on every thread the process has (nothing else runs while a recording loads).
    const std::vector<std::string> files = ListFrames(frames);
    images.resize(files.size());
    ParallelFor(static_cast<int>(files.size()), at::get_num_threads(),
                [&](int i) { images[i] = preparer.Prepare(ReadColorImage(files[i]), files[i]); });
    return images;
  }
  cv::VideoCapture video = OpenVideoFile(frames);
  StderrCapture library_output;  // what the decoder says when it gives up goes into the error
  const auto said = [&] {
    const std::string line = library_output.LastLine();
    return line.empty() ? std::string() : " (" + line + ")";
  };
  cv::Mat frame;
  while (video.read(frame)) images.push_back(preparer.Prepare(frame, Cat(frames, " frame ", images.size())));
  if (images.empty()) throw Error(Cat(frames, ": video has no frames", said()));
  return images;
}

NetworkDepthSource::NetworkDepthSource(const std::string& frames, const Camera& camera, ResnetGenerator g_depth,
                                       int size, double z_max_mm, torch::Device device)
    : NetworkDepthSource(std::make_shared<RecordedFrames>(LoadPreparedFrames(frames, FramePreparer(camera, size))),
                         camera, std::move(g_depth), size, z_max_mm, device) {}

NetworkDepthSource::NetworkDepthSource(std::shared_ptr<const FrameStore> frames, const Camera& camera,
                                       ResnetGenerator g_depth, int size, double z_max_mm, torch::Device device)
    : frames_(std::move(frames)),
      square_(camera.Undistorted().CenterSquare(size)),
      mask_(FramePreparer(camera, size).SquareMask()),
      g_depth_(std::move(g_depth)),
      z_max_mm_(z_max_mm),
      device_(device) {
  g_depth_->to(device_);
  g_depth_->eval();
}

cv::Mat1f NetworkDepthSource::Depth(int index) { return DepthOf(frames_->Frame(index)); }

bool NetworkDepthSource::FacesWall(int index) { return ddvnb::FacesWall(frames_->Frame(index), mask_); }

cv::Mat1f NetworkDepthSource::DepthOf(const cv::Mat3b& prepared) {
  return PredictDepth(g_depth_, {prepared}, z_max_mm_, device_).front();
}

PoseNetEgoMotion::PoseNetEgoMotion(PoseNet net, double z_max_mm, torch::Device device)
    : net_(std::move(net)), z_max_mm_(z_max_mm), device_(device) {
  net_->to(device_);
  net_->eval();
}

Eigen::Isometry3d PoseNetEgoMotion::RefFromCur(int, const cv::Mat1f& ref_depth, int cur_index, DepthSource& depth) {
  torch::NoGradGuard no_grad;
  const auto tensor = [&](const cv::Mat1f& depth) {
    return NormalizeDepth(torch::from_blob(const_cast<float*>(depth.ptr<float>()), {1, 1, depth.rows, depth.cols},
                                           torch::kFloat32)
                              .clone(),
                          z_max_mm_)
        .to(device_);
  };
  const torch::Tensor pose =
      net_->forward(tensor(ref_depth), tensor(depth.Depth(cur_index))).to(torch::kCPU).to(torch::kFloat64);
  Vector6d v;
  for (int k = 0; k < 6; ++k) v[k] = pose[0][k].item<double>();
  return PoseFromVector(v);
}

OracleEgoMotion::OracleEgoMotion(Trajectory truth, const Eigen::Isometry3d& bias_per_frame)
    : truth_(std::move(truth)), bias_(bias_per_frame) {}

Eigen::Isometry3d OracleEgoMotion::RefFromCur(int ref_index, const cv::Mat1f&, int cur_index, DepthSource&) {
  Eigen::Isometry3d relative =
      RelativePose(truth_.at(ref_index).world_from_cam, truth_.at(cur_index).world_from_cam);
  for (int i = ref_index; i < cur_index; ++i) relative = relative * bias_;
  return relative;
}

}  // namespace ddvnb
