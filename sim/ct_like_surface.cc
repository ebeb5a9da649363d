#include "sim/ct_like_surface.h"

#include <cmath>
#include <random>

#include "core/config.h"
#include "core/error.h"
#include "sim/mesh_simplifier.h"
#include "sim/mesh_voxelizer.h"
#include "sim/voxel_grid.h"

namespace ddvnb {
namespace {

// Separable Gaussian blur of the grid's values, in place (the border replicated).
void Blur(VoxelGrid<float>* grid, double sigma_voxels) {
  if (sigma_voxels <= 0) return;
  const int radius = int(std::ceil(3 * sigma_voxels));
  std::vector<float> kernel(2 * radius + 1);
  float total = 0;
  for (int k = -radius; k <= radius; ++k) total += kernel[k + radius] = float(std::exp(-0.5 * k * k / (sigma_voxels * sigma_voxels)));
  for (float& w : kernel) w /= total;
  const int n[3] = {grid->nx, grid->ny, grid->nz};
  std::vector<float> line;
  for (int axis = 0; axis < 3; ++axis) {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    line.resize(n[axis]);
    int i[3];
    for (i[b] = 0; i[b] < n[b]; ++i[b])
      for (i[a] = 0; i[a] < n[a]; ++i[a]) {
        for (i[axis] = 0; i[axis] < n[axis]; ++i[axis]) line[i[axis]] = grid->values[grid->Index(i[0], i[1], i[2])];
        for (i[axis] = 0; i[axis] < n[axis]; ++i[axis]) {
          float sum = 0;
          for (int k = -radius; k <= radius; ++k) sum += kernel[k + radius] * line[std::clamp(i[axis] + k, 0, n[axis] - 1)];
          grid->values[grid->Index(i[0], i[1], i[2])] = sum;
        }
      }
  }
}

}  // namespace

void CtLikeSurfaceOptions::Check(const std::string& context) const {
  CheckOption(voxel_mm >= 0.2 && voxel_mm <= 2, context, "voxel_mm", "must be in [0.2, 2]", voxel_mm);
  CheckOption(boundary_noise >= 0 && boundary_noise < 0.5, context, "boundary_noise", "must be in [0, 0.5)",
              boundary_noise);
  CheckOption(smoothing_voxels >= 0 && smoothing_voxels <= 3, context, "smoothing_voxels", "must be in [0, 3]",
              smoothing_voxels);
  CheckOption(simplify_error_mm >= 0 && simplify_error_mm <= voxel_mm, context, "simplify_error_mm",
              "must be in [0, voxel_mm]", simplify_error_mm);
  CheckOption(cut_mm >= 0, context, "cut_mm", "must be >= 0", cut_mm);
}

TriangleMesh CtLikeSurface(const TriangleMesh& model_surface, const Eigen::Vector3d& entry_mm,
                           const Eigen::Vector3d& axis, const CtLikeSurfaceOptions& options, uint64_t seed) {
  options.Check();
  const VoxelGrid<uint8_t> label = VoxelizeInside(model_surface, options.voxel_mm, 3 * options.voxel_mm);
  VoxelGrid<float> field;
  field.origin_mm = label.origin_mm;
  field.voxel_mm = label.voxel_mm;
  field.nx = label.nx, field.ny = label.ny, field.nz = label.nz;
  field.values.resize(label.values.size());
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> noise(-float(options.boundary_noise), float(options.boundary_noise));
  for (size_t i = 0; i < label.values.size(); ++i) field.values[i] = 0.5f - label.values[i] + noise(rng);
  Blur(&field, options.smoothing_voxels);
  for (float& v : field.values)
    if (std::abs(v) < 1e-6f) v = 1e-6f;
  TriangleMesh mesh = MeshZeroLevelSet(field);
  KeepLargestComponent(&mesh);
  if (mesh.faces.empty()) throw Error("ct_like: the surface has no lumen at this voxel size");
  if (options.simplify_error_mm > 0) {
    SimplifyOptions simplify;
    simplify.max_error_mm = options.simplify_error_mm;
    SimplifyMesh(&mesh, simplify);
  }
  if (options.cut_mm > 0) {
    const Eigen::Vector3d direction = axis.normalized();
    std::vector<Eigen::Vector3i> kept;
    for (const Eigen::Vector3i& f : mesh.faces) {
      const Eigen::Vector3d centroid =
          (mesh.vertices[f[0]] + mesh.vertices[f[1]] + mesh.vertices[f[2]]).cast<double>() / 3;
      if ((centroid - entry_mm).dot(direction) >= options.cut_mm) kept.push_back(f);
    }
    mesh.faces = std::move(kept);
    KeepLargestComponent(&mesh);
  }
  for (Eigen::Vector3f& v : mesh.vertices) v = (options.scanner_from_model * v.cast<double>()).cast<float>();
  return mesh;
}

}  // namespace ddvnb
