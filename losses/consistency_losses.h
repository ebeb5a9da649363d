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

// L_rec_x^ of the paper (eqs. 1-2): G_image's frames of a virtual pair (t-n, t), x^_(t-n) warped into t with the
// simulator's true depth of t and the true (t-n)_from_t, against x^_t, over the pixels whose true depth both frames
// have (a ray that met nothing, 0, has no point to move). x_hat_* (N,3,H,W); *_depth_mm (N,1,H,W) true depth;
// prev_from_cur (N,4,4); K (N,3,3) of each pair's sequence.
torch::Tensor GeneratedViewConsistencyLoss(const torch::Tensor& x_hat_prev, const torch::Tensor& x_hat_cur,
                                           const torch::Tensor& prev_depth_mm, const torch::Tensor& cur_depth_mm,
                                           const torch::Tensor& prev_from_cur, const torch::Tensor& K);

// L_rec_x (eq. 3) and L_gc (eqs. 5-6) of a real pair: x_(t-n) warped into t with G_depth's depth of both frames and
// the ego-motion net's (t-n)_from_t, counted where both views see tissue: the scope mask (N,1,H,W, 1 inside) of
// t, and that of t-n carried along by the warp.
struct RealPairLosses {
  torch::Tensor rec_x, gc;
};
RealPairLosses RealPairConsistencyLosses(const torch::Tensor& x_prev, const torch::Tensor& x_cur,
                                         const torch::Tensor& prev_depth_mm, const torch::Tensor& cur_depth_mm,
                                         const torch::Tensor& prev_from_cur, const torch::Tensor& K,
                                         const torch::Tensor& mask);

// Mean of `values` over pixels where `weights` (N,1,H,W) > 0, channels averaged.
torch::Tensor MaskedMean(const torch::Tensor& values, const torch::Tensor& weights);

}  // namespace ddvnb
