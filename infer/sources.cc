#include "infer/sources.h"

#include <algorithm>
#include <filesystem>

#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "core/error.h"
#include "core/frame_preparation.h"
#include "core/image_io.h"
#include "core/se3.h"
#include "core/stderr_capture.h"
#include "nets/depth_encoding.h"
#include "nets/depth_prediction.h"

namespace ddvnb {
namespace fs = std::filesystem;

GroundTruthDepthSource::GroundTruthDepthSource(const std::string& depth_dir, const Camera& camera, int size)
    : files_(ListFrames(depth_dir)), camera_(camera), square_(camera.CenterSquare(size)) {}

cv::Mat1f GroundTruthDepthSource::Depth(int index) {
  return CenterSquareResize(ReadDepthPngOfSize(files_.at(index), camera_.width, camera_.height), square_.width,
                            cv::INTER_NEAREST);
}

void CheckVideoExtension(const std::string& path) {
  static const std::vector<std::string> kVideo = {".avi", ".mp4", ".m4v", ".mov", ".mkv", ".mpg",
                                                  ".mpeg", ".wmv", ".webm", ".ts", ".mts", ".m2ts"};
  const std::string extension = LowercaseExtension(path);
  if (std::find(kVideo.begin(), kVideo.end(), extension) != kVideo.end()) return;
  std::string videos;
  for (const std::string& known : kVideo) videos += " " + known;
  throw Error(Cat(path, ": not a frames folder nor a video file (", extension.empty() ? "no extension" : extension,
                  "; videos:", videos, ")"));
}

std::vector<cv::Mat3b> LoadPreparedFrames(const std::string& frames, const Camera& camera, int size) {
  const FramePreparer preparer(camera, size);
  std::vector<cv::Mat3b> images;
  if (fs::is_directory(frames)) {
    for (const std::string& file : ListFrames(frames)) images.push_back(preparer.Prepare(ReadColorImage(file), file));
    return images;
  }
  if (!fs::exists(frames)) throw Error(Cat(frames, ": no such frames folder or video"));
  CheckVideoExtension(frames);
  // FFmpeg first: it reads every container a bronchoscope records, and the other backends (GStreamer where its
  // plugins are installed) print over several lines when they fail. What the libraries print goes into the error.
  StderrCapture library_output;
  const auto log_level = cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  cv::VideoCapture video;
  if (!video.open(frames, cv::CAP_FFMPEG)) video.open(frames, cv::CAP_ANY);
  cv::utils::logging::setLogLevel(log_level);
  const auto said = [&] {
    const std::string line = library_output.LastLine();
    return line.empty() ? std::string() : " (" + line + ")";
  };
  if (!video.isOpened()) throw Error(Cat(frames, ": cannot open as a video", said()));
  cv::Mat frame;
  while (video.read(frame)) images.push_back(preparer.Prepare(frame, Cat(frames, " frame ", images.size())));
  if (images.empty()) throw Error(Cat(frames, ": video has no frames", said()));
  return images;
}

NetworkDepthSource::NetworkDepthSource(const std::string& frames, const Camera& camera, ResnetGenerator g_depth,
                                       int size, double z_max_mm, torch::Device device)
    : images_(LoadPreparedFrames(frames, camera, size)),
      square_(camera.Undistorted().CenterSquare(size)),
      g_depth_(std::move(g_depth)),
      z_max_mm_(z_max_mm),
      device_(device) {
  g_depth_->to(device_);
  g_depth_->eval();
}

cv::Mat1f NetworkDepthSource::Depth(int index) {
  return PredictDepth(g_depth_, {images_.at(index)}, z_max_mm_, device_).front();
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
