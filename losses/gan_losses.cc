#include "losses/gan_losses.h"

namespace ddvnb {

torch::Tensor LsganGeneratorLoss(const torch::Tensor& fake_scores) { return (fake_scores - 1).pow(2).mean(); }

torch::Tensor LsganDiscriminatorLoss(const torch::Tensor& real_scores, const torch::Tensor& fake_scores) {
  return 0.5 * ((real_scores - 1).pow(2).mean() + fake_scores.pow(2).mean());
}

torch::Tensor L1Loss(const torch::Tensor& a, const torch::Tensor& b) { return (a - b).abs().mean(); }

torch::Tensor DepthAsImage(const torch::Tensor& depth) {
  TORCH_CHECK(depth.dim() == 4 && depth.size(1) == 1, "depth must be (N,1,H,W), got ", depth.sizes());
  return depth.repeat({1, 3, 1, 1});
}

torch::Tensor ImageAsDepth(const torch::Tensor& rgb) {
  TORCH_CHECK(rgb.dim() == 4 && rgb.size(1) == 3, "image must be (N,3,H,W), got ", rgb.sizes());
  return 0.299 * rgb.slice(1, 0, 1) + 0.587 * rgb.slice(1, 1, 2) + 0.114 * rgb.slice(1, 2, 3);
}

}  // namespace ddvnb
