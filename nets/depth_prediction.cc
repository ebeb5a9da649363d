#include "nets/depth_prediction.h"

#include "nets/depth_encoding.h"
#include "nets/tensor_image.h"

namespace ddvnb {

std::vector<cv::Mat1f> PredictDepth(ResnetGenerator& g_depth, const std::vector<cv::Mat3b>& frames, double z_max_mm,
                                    torch::Device device) {
  torch::NoGradGuard no_grad;
  const torch::Tensor depth_mm =
      DenormalizeDepth(g_depth->forward(FramesToTensor(frames).to(device)), z_max_mm).to(torch::kCPU);
  std::vector<cv::Mat1f> maps;
  for (int64_t i = 0; i < depth_mm.size(0); ++i) maps.push_back(TensorToDepth(depth_mm[i]));
  return maps;
}

}  // namespace ddvnb
