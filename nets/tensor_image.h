#pragma once
// Between OpenCV images and the tensors the nets take (DESIGN.md): frames are BGR 8-bit on disk and RGB in
// [-1, 1] for the nets; depth is mm in both (normalise with depth_encoding.h).
#include <vector>

#include <opencv2/core.hpp>
#include <torch/torch.h>

namespace ddvnb {

// Equally sized BGR frames -> (N,3,H,W) float RGB in [-1, 1].
torch::Tensor FramesToTensor(const std::vector<cv::Mat3b>& frames_bgr);
// Equally sized depth maps (mm) -> (N,1,H,W) float.
torch::Tensor DepthToTensor(const std::vector<cv::Mat1f>& depth_mm);
// (3,H,W) or (1,3,H,W) RGB in [-1, 1] -> BGR 8-bit.
cv::Mat3b TensorToFrame(const torch::Tensor& rgb);
// (H,W), (1,H,W) or (1,1,H,W) -> float map.
cv::Mat1f TensorToDepth(const torch::Tensor& depth);

}  // namespace ddvnb
