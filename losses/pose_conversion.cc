#include "losses/pose_conversion.h"

namespace ddvnb {

torch::Tensor PoseVectorToMatrix(const torch::Tensor& v) {
  TORCH_CHECK(v.dim() == 2 && v.size(1) == 6, "pose vectors must be (N,6), got ", v.sizes());
  const torch::Tensor rx = v.select(1, 3), ry = v.select(1, 4), rz = v.select(1, 5);
  const torch::Tensor cx = rx.cos(), sx = rx.sin(), cy = ry.cos(), sy = ry.sin(), cz = rz.cos(), sz = rz.sin();
  // Rz Ry Rx written out.
  const torch::Tensor r00 = cz * cy, r01 = cz * sy * sx - sz * cx, r02 = cz * sy * cx + sz * sx;
  const torch::Tensor r10 = sz * cy, r11 = sz * sy * sx + cz * cx, r12 = sz * sy * cx - cz * sx;
  const torch::Tensor r20 = -sy, r21 = cy * sx, r22 = cy * cx;
  const torch::Tensor zero = torch::zeros_like(rx), one = torch::ones_like(rx);
  const torch::Tensor rows[4] = {
      torch::stack({r00, r01, r02, v.select(1, 0)}, 1), torch::stack({r10, r11, r12, v.select(1, 1)}, 1),
      torch::stack({r20, r21, r22, v.select(1, 2)}, 1), torch::stack({zero, zero, zero, one}, 1)};
  return torch::stack({rows[0], rows[1], rows[2], rows[3]}, 1);
}

torch::Tensor MatrixToPoseVector(const torch::Tensor& m) {
  TORCH_CHECK(m.dim() == 3 && m.size(1) == 4 && m.size(2) == 4, "transforms must be (N,4,4), got ", m.sizes());
  const torch::Tensor r00 = m.select(1, 0).select(1, 0), r10 = m.select(1, 1).select(1, 0);
  const torch::Tensor r20 = m.select(1, 2).select(1, 0), r21 = m.select(1, 2).select(1, 1);
  const torch::Tensor r22 = m.select(1, 2).select(1, 2);
  const torch::Tensor ry = torch::atan2(-r20, torch::sqrt(r00 * r00 + r10 * r10));
  const torch::Tensor rx = torch::atan2(r21, r22), rz = torch::atan2(r10, r00);
  return torch::stack({m.select(1, 0).select(1, 3), m.select(1, 1).select(1, 3), m.select(1, 2).select(1, 3), rx, ry, rz},
                      1);
}

}  // namespace ddvnb
