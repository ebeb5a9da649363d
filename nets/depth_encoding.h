#pragma once
// How networks see depth (DESIGN.md): d = 2 * clamp(z / z_max, 0, 1) - 1, z in mm; the inverse maps -1 (no
// depth, or the camera itself) back to 0 mm.
#include <torch/torch.h>

namespace ddvnb {

inline torch::Tensor NormalizeDepth(const torch::Tensor& depth_mm, double z_max_mm) {
  return 2 * (depth_mm / z_max_mm).clamp(0, 1) - 1;
}

inline torch::Tensor DenormalizeDepth(const torch::Tensor& normalized, double z_max_mm) {
  return (normalized.clamp(-1, 1) + 1) * (0.5 * z_max_mm);
}

}  // namespace ddvnb
