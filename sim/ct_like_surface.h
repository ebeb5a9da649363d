#pragma once
// An airway surface as a CT segmentation would give it, from a model's surface: the lumen voxelised at a scan's
// resolution, a little noise at its boundary, smoothed, meshed at the half-way level (as marching cubes does on a
// label map), the trachea cut open where the scan's field of view begins, and moved into a scanner's frame.
// Meshes that come without a centreline, for measuring centreline extraction against the model's own axes.
#include <cstdint>
#include <string>

#include <Eigen/Geometry>

#include "sim/triangle_mesh.h"

namespace ddvnb {

struct CtLikeSurfaceOptions {
  double voxel_mm = 0.7;           // the scan's voxel
  double boundary_noise = 0.3;     // uniform noise on the label (0 outside, 1 inside) before smoothing, +-
  double smoothing_voxels = 0.8;   // Gaussian sigma of the smoothing, in voxels
  double simplify_error_mm = 0.05; // decimation, as segmentation tools export
  // The scan's top edge: faces closer than this to the trachea's entry (along its axis) are cut away, leaving it
  // open. 0 keeps it closed.
  double cut_mm = 10;
  Eigen::Isometry3d scanner_from_model = Eigen::Isometry3d::Identity();
  void Check(const std::string& context = "ct_like") const;
};

// `entry_mm` and `axis` (into the airway) locate the trachea's entry in the model's frame.
TriangleMesh CtLikeSurface(const TriangleMesh& model_surface, const Eigen::Vector3d& entry_mm,
                           const Eigen::Vector3d& axis, const CtLikeSurfaceOptions& options, uint64_t seed);

}  // namespace ddvnb
