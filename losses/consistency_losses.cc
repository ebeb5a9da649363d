#include "losses/consistency_losses.h"

namespace ddvnb {

torch::Tensor MaskedMean(const torch::Tensor& values, const torch::Tensor& weights) {
  const torch::Tensor w = weights.to(values.dtype());
  const torch::Tensor count = w.sum() * values.size(1);
  return (values * w).sum() / count.clamp_min(1.0);
}

namespace {
torch::Tensor Weights(const WarpResult& warp, const torch::Tensor& mask) {
  return mask.defined() ? warp.valid * mask.to(warp.valid.dtype()) : warp.valid;
}
}  // namespace

torch::Tensor ViewConsistencyLoss(const WarpResult& warp, const torch::Tensor& target, const torch::Tensor& mask) {
  TORCH_CHECK(warp.warped.sizes() == target.sizes(), "view consistency: warped ", warp.warped.sizes(), " vs target ",
              target.sizes());
  return MaskedMean((warp.warped - target).abs(), Weights(warp, mask));
}

torch::Tensor GeometryConsistencyLoss(const WarpResult& warp, const torch::Tensor& mask) {
  TORCH_CHECK(warp.sampled_source_depth.defined(), "geometry consistency needs a warp made with the source depth");
  const torch::Tensor sum = (warp.projected_depth + warp.sampled_source_depth).clamp_min(1e-6);
  const torch::Tensor difference = (warp.projected_depth - warp.sampled_source_depth).abs() / sum;
  return MaskedMean(difference, Weights(warp, mask));
}

torch::Tensor GeneratedViewConsistencyLoss(const torch::Tensor& x_hat_prev, const torch::Tensor& x_hat_cur,
                                           const torch::Tensor& prev_depth_mm, const torch::Tensor& cur_depth_mm,
                                           const torch::Tensor& prev_from_cur, const torch::Tensor& K) {
  const WarpResult warp =
      InverseWarp(x_hat_prev, cur_depth_mm, prev_from_cur, K, {}, (prev_depth_mm > 0).to(x_hat_prev.dtype()));
  return ViewConsistencyLoss(warp, x_hat_cur);
}

RealPairLosses RealPairConsistencyLosses(const torch::Tensor& x_prev, const torch::Tensor& x_cur,
                                         const torch::Tensor& prev_depth_mm, const torch::Tensor& cur_depth_mm,
                                         const torch::Tensor& prev_from_cur, const torch::Tensor& K,
                                         const torch::Tensor& mask) {
  const WarpResult warp = InverseWarp(x_prev, cur_depth_mm, prev_from_cur, K, prev_depth_mm, mask);
  return {ViewConsistencyLoss(warp, x_cur, mask), GeometryConsistencyLoss(warp, mask)};
}

}  // namespace ddvnb
