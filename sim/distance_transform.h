#pragma once
// Exact Euclidean distance transforms of voxel masks (Felzenszwalb and Huttenlocher's separable lower envelope
// of parabolas: linear in the voxels), for a lumen's radius at every voxel.
#include "sim/voxel_grid.h"

namespace ddvnb {

// For each voxel where `mask` is non-zero, the distance (mm) from its centre to the nearest centre of a voxel
// where it is zero (the grid's outside counts as zero); 0 where the mask is zero.
VoxelGrid<float> DistanceToOutside(const VoxelGrid<uint8_t>& mask);

}  // namespace ddvnb
