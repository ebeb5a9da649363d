#include "losses/pose_loss.h"

namespace ddvnb {

torch::Tensor PoseLoss(const torch::Tensor& predicted, const torch::Tensor& truth, double rotation_weight) {
  TORCH_CHECK(predicted.dim() == 2 && predicted.size(1) == 6 && predicted.sizes() == truth.sizes(),
              "pose loss expects two (N,6), got ", predicted.sizes(), " and ", truth.sizes());
  const torch::Tensor difference = predicted - truth;
  // sqrt(x + eps): the norm's gradient stays finite at a perfect prediction.
  const auto norm = [](const torch::Tensor& x) { return (x.pow(2).sum(1) + 1e-12).sqrt(); };
  return (norm(difference.slice(1, 0, 3)) + rotation_weight * norm(difference.slice(1, 3, 6))).mean();
}

}  // namespace ddvnb
