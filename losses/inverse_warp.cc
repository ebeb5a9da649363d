#include "losses/inverse_warp.h"

namespace ddvnb {
namespace F = torch::nn::functional;

torch::Tensor IntrinsicsTensor(double fx, double fy, double cx, double cy) {
  return torch::tensor({fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0}, torch::kFloat64).view({3, 3});
}

WarpResult InverseWarp(const torch::Tensor& source, const torch::Tensor& target_depth,
                       const torch::Tensor& source_from_target, const torch::Tensor& K,
                       const torch::Tensor& source_depth, const torch::Tensor& source_mask) {
  TORCH_CHECK(source.dim() == 4 && target_depth.dim() == 4 && target_depth.size(1) == 1, "warp: bad shapes ",
              source.sizes(), " ", target_depth.sizes());
  TORCH_CHECK(source.size(0) == target_depth.size(0) && source.size(2) == target_depth.size(2) &&
                  source.size(3) == target_depth.size(3),
              "warp: source and target depth differ in size: ", source.sizes(), " vs ", target_depth.sizes());
  const int64_t n = source.size(0), h = source.size(2), w = source.size(3);
  const auto options = target_depth.options();
  const torch::Tensor k = (K.dim() == 2 ? K.unsqueeze(0).expand({n, 3, 3}) : K).to(options);
  const torch::Tensor k_inv = torch::inverse(k);

  // Homogeneous pixel grid (3, H*W): (u, v, 1), u along the width.
  const torch::Tensor v = torch::arange(h, options).view({h, 1}).expand({h, w});
  const torch::Tensor u = torch::arange(w, options).view({1, w}).expand({h, w});
  const torch::Tensor pixels = torch::stack({u, v, torch::ones_like(u)}, 0).view({1, 3, h * w});
  const torch::Tensor depth = target_depth.view({n, 1, h * w});
  const torch::Tensor points_target = k_inv.matmul(pixels) * depth;  // (N,3,HW), camera-space z = depth
  const torch::Tensor transform = source_from_target.to(options);
  const torch::Tensor points_source =
      transform.slice(1, 0, 3).slice(2, 0, 3).matmul(points_target) + transform.slice(1, 0, 3).slice(2, 3, 4);
  const torch::Tensor projected = k.matmul(points_source);
  const torch::Tensor z = projected.select(1, 2).unsqueeze(1);  // (N,1,HW)
  const torch::Tensor safe_z = torch::where(z.abs() < 1e-6, torch::full_like(z, 1e-6), z);
  const torch::Tensor us = projected.select(1, 0).unsqueeze(1) / safe_z;
  const torch::Tensor vs = projected.select(1, 1).unsqueeze(1) / safe_z;

  const torch::Tensor valid =
      ((depth > 0) & (z > 1e-3) & (us >= 0) & (us <= w - 1) & (vs >= 0) & (vs <= h - 1)).to(options.dtype());
  // grid_sample with align_corners: -1 and +1 are the centres of the first and last pixels.
  const torch::Tensor grid =
      torch::cat({2 * us / std::max<int64_t>(w - 1, 1) - 1, 2 * vs / std::max<int64_t>(h - 1, 1) - 1}, 1)
          .view({n, 2, h, w})
          .permute({0, 2, 3, 1});
  const auto sample = [&](const torch::Tensor& image) {
    return F::grid_sample(image, grid.to(image.dtype()),
                          F::GridSampleFuncOptions().mode(torch::kBilinear).padding_mode(torch::kZeros).align_corners(true));
  };
  WarpResult result;
  result.valid = valid.view({n, 1, h, w});
  result.warped = sample(source) * result.valid.to(source.dtype());
  result.projected_depth = z.view({n, 1, h, w});
  if (source_depth.defined()) {
    result.sampled_source_depth = sample(source_depth);
    // Where the source has no surface, the comparison means nothing.
    result.valid = result.valid * (result.sampled_source_depth > 0).to(options.dtype());
  }
  if (source_mask.defined())  // bilinear weights sum to 1: below it, a sampled neighbour lies outside the mask
    result.valid = result.valid * (sample(source_mask.to(options.dtype())) > 1 - 1e-3).to(options.dtype());
  return result;
}

}  // namespace ddvnb
