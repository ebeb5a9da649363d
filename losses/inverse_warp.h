#pragma once
// View synthesis as an inverse warp (DESIGN.md): every target pixel, lifted with the target depth and moved by
// source_from_target, is projected into the source, and the source is sampled there (bilinear, differentiable).
// This is the equivalent of the paper's eq. (1) forward warp with t_from_(t-n); source_from_target is what
// PoseNet(z_source, z_target) predicts. Pixel centres at integer coordinates (align_corners = true).
#include <torch/torch.h>

namespace ddvnb {

struct WarpResult {
  torch::Tensor warped;            // (N,C,H,W) source sampled at the projections; 0 where invalid
  torch::Tensor valid;             // (N,1,H,W) float 1/0: target depth > 0, in front of and inside the source
  torch::Tensor projected_depth;   // (N,1,H,W) z of the target's points in the source frame (mm)
  torch::Tensor sampled_source_depth;  // (N,1,H,W) the source depth sampled there; undefined without one
};

// source (N,C,H,W); target_depth (N,1,H,W) in mm, 0 = invalid; source_from_target (N,4,4); K (3,3) or (N,3,3)
// at this resolution; source_depth (N,1,H,W) mm, optional (for geometry consistency); source_mask (N,1,H,W), 1
// where the source sees tissue, optional: warped alike, a pixel stays valid only where all of the source pixels it
// samples are inside it.
WarpResult InverseWarp(const torch::Tensor& source, const torch::Tensor& target_depth,
                       const torch::Tensor& source_from_target, const torch::Tensor& K,
                       const torch::Tensor& source_depth = {}, const torch::Tensor& source_mask = {});

// A (3,3) double K as a tensor.
torch::Tensor IntrinsicsTensor(double fx, double fy, double cx, double cy);

}  // namespace ddvnb
