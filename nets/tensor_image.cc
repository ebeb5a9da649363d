#include "nets/tensor_image.h"

#include <opencv2/imgproc.hpp>

namespace ddvnb {

torch::Tensor FramesToTensor(const std::vector<cv::Mat3b>& frames_bgr) {
  TORCH_CHECK(!frames_bgr.empty(), "no frames to convert");
  const int rows = frames_bgr[0].rows, cols = frames_bgr[0].cols;
  torch::Tensor out = torch::empty({int64_t(frames_bgr.size()), rows, cols, 3}, torch::kUInt8);
  for (size_t i = 0; i < frames_bgr.size(); ++i) {
    TORCH_CHECK(frames_bgr[i].rows == rows && frames_bgr[i].cols == cols, "frames of different sizes");
    cv::Mat rgb(rows, cols, CV_8UC3, out[int64_t(i)].data_ptr<uint8_t>());
    cv::cvtColor(frames_bgr[i], rgb, cv::COLOR_BGR2RGB);
  }
  return out.permute({0, 3, 1, 2}).to(torch::kFloat32) / 127.5 - 1;
}

torch::Tensor DepthToTensor(const std::vector<cv::Mat1f>& depth_mm) {
  TORCH_CHECK(!depth_mm.empty(), "no depth maps to convert");
  const int rows = depth_mm[0].rows, cols = depth_mm[0].cols;
  torch::Tensor out = torch::empty({int64_t(depth_mm.size()), 1, rows, cols});
  for (size_t i = 0; i < depth_mm.size(); ++i) {
    TORCH_CHECK(depth_mm[i].rows == rows && depth_mm[i].cols == cols, "depth maps of different sizes");
    cv::Mat1f view(rows, cols, out[int64_t(i)].data_ptr<float>());
    depth_mm[i].copyTo(view);
  }
  return out;
}

cv::Mat3b TensorToFrame(const torch::Tensor& rgb) {
  const torch::Tensor hwc = ((rgb.detach().to(torch::kCPU).to(torch::kFloat32).reshape({3, rgb.size(-2), rgb.size(-1)})
                                  .clamp(-1, 1) + 1) * 127.5).round().to(torch::kUInt8).permute({1, 2, 0}).contiguous();
  const cv::Mat view(int(hwc.size(0)), int(hwc.size(1)), CV_8UC3, hwc.data_ptr<uint8_t>());
  cv::Mat3b bgr;
  cv::cvtColor(view, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

cv::Mat1f TensorToDepth(const torch::Tensor& depth) {
  const torch::Tensor map = depth.detach().to(torch::kCPU).to(torch::kFloat32).reshape({depth.size(-2), depth.size(-1)})
                                .contiguous();
  return cv::Mat1f(int(map.size(0)), int(map.size(1)), map.data_ptr<float>()).clone();
}

}  // namespace ddvnb
