#pragma once
// Which voxels of a grid lie inside a closed surface, for measuring a lumen (its centreline, its radius).
#include "sim/triangle_mesh.h"
#include "sim/voxel_grid.h"

namespace ddvnb {

// 1 where a voxel's centre lies inside `mesh`, 0 elsewhere, on a grid of `voxel_mm` covering its bounds with
// `margin_mm` around. Inside is decided by the parity of the surface's crossings along the grid's columns in x,
// y and z, by majority: a column whose crossings do not pair up (past a hole left open, or a non-manifold edge)
// abstains, so a few defects do not flood a row.
VoxelGrid<uint8_t> VoxelizeInside(const TriangleMesh& mesh, double voxel_mm, double margin_mm);

}  // namespace ddvnb
