#include "infer/sources.h"

#include <filesystem>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "core/error.h"
#include "core/image_io.h"
#include "core/se3.h"
#include "nets/depth_encoding.h"

namespace ddvnb {
namespace fs = std::filesystem;

GroundTruthDepthSource::GroundTruthDepthSource(const std::string& depth_dir, const Camera& camera, int size)
    : files_(ListFrames(depth_dir)), camera_(camera), square_(camera.CenterSquare(size)) {}

cv::Mat1f GroundTruthDepthSource::Depth(int index) {
  const cv::Mat1f depth = ReadDepthPng(files_.at(index));
  if (depth.cols != camera_.width || depth.rows != camera_.height)
    throw Error(Cat(files_[index], ": depth is ", depth.cols, "x", depth.rows, " but the camera is ", camera_.width,
                    "x", camera_.height));
  return CenterSquareResize(depth, square_.width, cv::INTER_NEAREST);
}

NetworkDepthSource::NetworkDepthSource(const std::string& frames, const Camera& camera, ResnetGenerator g_depth,
                                       int size, double z_max_mm, torch::Device device)
    : square_(camera.CenterSquare(size)), g_depth_(std::move(g_depth)), z_max_mm_(z_max_mm), device_(device) {
  // Frames are decoded once: a video cannot be re-read at random, and frames are small at the net's size.
  cv::Mat1b mask;
  if (!camera.mask_path.empty()) mask = ReadMask(camera.mask_path);
  const auto prepare = [&](const cv::Mat& frame, const std::string& name) {
    if (frame.cols != camera.width || frame.rows != camera.height)
      throw Error(Cat(name, ": frame is ", frame.cols, "x", frame.rows, " but the camera is ", camera.width, "x",
                      camera.height));
    cv::Mat image = frame;
    if (camera.HasDistortion()) {
      cv::Mat undistorted;
      const cv::Matx33d k(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
      cv::undistort(image, undistorted, k, std::vector<double>(camera.distortion.begin(), camera.distortion.end()));
      image = undistorted;
    }
    if (!mask.empty()) {
      if (mask.size() != image.size()) throw Error(Cat(camera.mask_path, ": mask size differs from the frames"));
      cv::Mat masked = cv::Mat::zeros(image.size(), image.type());
      image.copyTo(masked, mask);
      image = masked;
    }
    images_.push_back(CenterSquareResize(image, size, cv::INTER_AREA));
  };
  if (fs::is_directory(frames)) {
    for (const std::string& file : ListFrames(frames)) prepare(ReadColorImage(file), file);
  } else {
    cv::VideoCapture video(frames);
    if (!video.isOpened()) throw Error(Cat(frames, ": cannot open as a frames folder or a video"));
    cv::Mat frame;
    while (video.read(frame)) prepare(frame, Cat(frames, " frame ", images_.size()));
    if (images_.empty()) throw Error(Cat(frames, ": video has no frames"));
  }
  g_depth_->to(device_);
  g_depth_->eval();
}

cv::Mat1f NetworkDepthSource::Depth(int index) {
  torch::NoGradGuard no_grad;
  const cv::Mat3b& bgr = images_.at(index);
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  const torch::Tensor image =
      torch::from_blob(rgb.data, {1, rgb.rows, rgb.cols, 3}, torch::kUInt8).permute({0, 3, 1, 2}).to(torch::kFloat32);
  const torch::Tensor normalized = (image / 127.5 - 1).to(device_);
  const torch::Tensor depth = DenormalizeDepth(g_depth_->forward(normalized), z_max_mm_).to(torch::kCPU).contiguous();
  cv::Mat1f out(bgr.rows, bgr.cols);
  std::memcpy(out.data, depth.data_ptr<float>(), sizeof(float) * out.total());
  return out;
}

PoseNetEgoMotion::PoseNetEgoMotion(PoseNet net, double z_max_mm, torch::Device device)
    : net_(std::move(net)), z_max_mm_(z_max_mm), device_(device) {
  net_->to(device_);
  net_->eval();
}

Eigen::Isometry3d PoseNetEgoMotion::RefFromCur(int, const cv::Mat1f& ref_depth, int, const cv::Mat1f& cur_depth) {
  torch::NoGradGuard no_grad;
  const auto tensor = [&](const cv::Mat1f& depth) {
    return NormalizeDepth(torch::from_blob(const_cast<float*>(depth.ptr<float>()), {1, 1, depth.rows, depth.cols},
                                           torch::kFloat32)
                              .clone(),
                          z_max_mm_)
        .to(device_);
  };
  const torch::Tensor pose = net_->forward(tensor(ref_depth), tensor(cur_depth)).to(torch::kCPU).to(torch::kFloat64);
  Vector6d v;
  for (int k = 0; k < 6; ++k) v[k] = pose[0][k].item<double>();
  return PoseFromVector(v);
}

OracleEgoMotion::OracleEgoMotion(Trajectory truth, const Eigen::Isometry3d& bias_per_frame)
    : truth_(std::move(truth)), bias_(bias_per_frame) {}

Eigen::Isometry3d OracleEgoMotion::RefFromCur(int ref_index, const cv::Mat1f&, int cur_index, const cv::Mat1f&) {
  Eigen::Isometry3d relative =
      RelativePose(truth_.at(ref_index).world_from_cam, truth_.at(cur_index).world_from_cam);
  for (int i = ref_index; i < cur_index; ++i) relative = relative * bias_;
  return relative;
}

}  // namespace ddvnb
