#pragma once
// G_depth's depth of frames already prepared for it (the net's square size, BGR 8-bit): what the tracker
// registers, what the depth trainer validates and what the ego-motion net is trained on when it learns from
// estimated depth. One place turns the net's [-1, 1] output into millimetres (depth_encoding.h).
#include <vector>

#include <opencv2/core.hpp>
#include <torch/torch.h>

#include "nets/resnet_generator.h"

namespace ddvnb {

// One depth map (mm, at the frames' size) per frame, the frames run as one batch on `device`; no gradients.
// The net's mode (eval for inference) is the caller's.
std::vector<cv::Mat1f> PredictDepth(ResnetGenerator& g_depth, const std::vector<cv::Mat3b>& frames, double z_max_mm,
                                    torch::Device device);

}  // namespace ddvnb
