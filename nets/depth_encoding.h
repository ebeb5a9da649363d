#pragma once
// How networks see depth (DESIGN.md): d = 2 * clamp(z / z_max, 0, 1) - 1, z in mm; the inverse maps -1 (no
// depth, or the camera itself) back to 0 mm.
#include <torch/torch.h>

namespace ddvnb {

inline torch::Tensor NormalizeDepth(const torch::Tensor& depth_mm, double z_max_mm) {
  return 2 * (depth_mm / z_max_mm).clamp(0, 1) - 1;
}

// A true (rendered) depth map as a net's target or input: a ray that met nothing within `far` (0 on disk) is as
// far as z_max (DESIGN.md), not at the camera; CT meshes have open ends.
inline torch::Tensor NormalizeTrueDepth(const torch::Tensor& depth_mm, double z_max_mm) {
  return NormalizeDepth(torch::where(depth_mm > 0, depth_mm, torch::full_like(depth_mm, z_max_mm)), z_max_mm);
}

inline torch::Tensor DenormalizeDepth(const torch::Tensor& normalized, double z_max_mm) {
  return (normalized.clamp(-1, 1) + 1) * (0.5 * z_max_mm);
}

}  // namespace ddvnb
