#pragma once
// DD-VNB's view- and geometry-consistency losses (paper eqs. 2-6), all means over the valid pixels V of a warp.
#include <torch/torch.h>

#include "losses/inverse_warp.h"

namespace ddvnb {

// (1/|V|) sum_{p in V} |w(source)(p) - target(p)|, averaged over channels. `mask` (N,1,H,W), optional, is the
// scope's image area. Zero (with a zero gradient) only when no pixel is valid.
torch::Tensor ViewConsistencyLoss(const WarpResult& warp, const torch::Tensor& target, const torch::Tensor& mask = {});

// SC-SfMLearner's geometry consistency: mean over V of |z_proj - z_sampled| / (z_proj + z_sampled), where z_proj
// is the target's depth moved into the source and z_sampled the source depth interpolated there. The warp must
// have been made with the source depth. No minimum mask size: a small valid region still counts.
torch::Tensor GeometryConsistencyLoss(const WarpResult& warp, const torch::Tensor& mask = {});

// Mean of `values` over pixels where `weights` (N,1,H,W) > 0, channels averaged.
torch::Tensor MaskedMean(const torch::Tensor& values, const torch::Tensor& weights);

}  // namespace ddvnb
