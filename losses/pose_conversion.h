#pragma once
// The torch side of DESIGN.md's 6-vector: (tx, ty, tz, rx, ry, rz) in mm and rad, R = Rz(rz) Ry(ry) Rx(rx),
// batched and differentiable; agrees with core/se3.h's Eigen pair.
#include <torch/torch.h>

namespace ddvnb {

// (N,6) -> (N,4,4) homogeneous transforms.
torch::Tensor PoseVectorToMatrix(const torch::Tensor& vectors);
// (N,4,4) -> (N,6); rx, rz in (-pi, pi], ry in [-pi/2, pi/2] (atan2 extraction).
torch::Tensor MatrixToPoseVector(const torch::Tensor& matrices);

}  // namespace ddvnb
