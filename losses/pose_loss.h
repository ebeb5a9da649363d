#pragma once
// The ego-motion loss of the paper (eq. 8): ||T - T^||_2 + w ||r - r^||_2 per pair (translation mm, Euler rad),
// averaged over the batch; w = 100 by default.
#include <torch/torch.h>

namespace ddvnb {

torch::Tensor PoseLoss(const torch::Tensor& predicted, const torch::Tensor& truth, double rotation_weight = 100.0);

}  // namespace ddvnb
