#pragma once
// Values on a regular grid of voxels in world millimetres (a distance field, an occupancy), and the surface where
// a scalar field crosses zero, meshed by marching tetrahedra: no ambiguous cases, so no cracks.
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/error.h"
#include "sim/triangle_mesh.h"

namespace ddvnb {

template <typename T>
struct VoxelGrid {
  Eigen::Vector3d origin_mm = Eigen::Vector3d::Zero();  // the centre of voxel (0, 0, 0)
  double voxel_mm = 1;
  int nx = 0, ny = 0, nz = 0;
  std::vector<T> values;  // x fastest

  int64_t Size() const { return int64_t(nx) * ny * nz; }
  int64_t Index(int x, int y, int z) const { return (int64_t(z) * ny + y) * nx + x; }
  Eigen::Vector3i Voxel(int64_t index) const {
    return Eigen::Vector3i(int(index % nx), int(index / nx % ny), int(index / nx / ny));
  }
  bool Contains(const Eigen::Vector3i& v) const {
    return v.x() >= 0 && v.y() >= 0 && v.z() >= 0 && v.x() < nx && v.y() < ny && v.z() < nz;
  }
  Eigen::Vector3d Point(int x, int y, int z) const { return origin_mm + voxel_mm * Eigen::Vector3d(x, y, z); }
  Eigen::Vector3d Point(int64_t index) const {
    const Eigen::Vector3i v = Voxel(index);
    return Point(v.x(), v.y(), v.z());
  }
  // The voxel whose centre is nearest to `point_mm` (maybe outside the grid).
  Eigen::Vector3i Nearest(const Eigen::Vector3d& point_mm) const {
    return ((point_mm - origin_mm) / voxel_mm).array().round().cast<int>();
  }
  // Covers `box` with a margin; throws Error naming `context` beyond `max_voxels`.
  void Cover(const Eigen::AlignedBox3d& box, double voxel, double margin_mm, T fill, const char* context,
             double max_voxels = 4e8) {
    voxel_mm = voxel;
    origin_mm = box.min() - Eigen::Vector3d::Constant(margin_mm);
    const Eigen::Vector3d extent = box.sizes() + Eigen::Vector3d::Constant(2 * margin_mm);
    nx = int(std::ceil(extent.x() / voxel)) + 1;
    ny = int(std::ceil(extent.y() / voxel)) + 1;
    nz = int(std::ceil(extent.z() / voxel)) + 1;
    if (double(nx) * ny * nz > max_voxels)
      throw Error(Cat(context, ": a grid of ", nx, "x", ny, "x", nz, " voxels of ", voxel, " mm is too large"));
    values.assign(size_t(Size()), fill);
  }
};

// The surface where `field` crosses zero (negative inside), its faces' normals pointing from inside to outside;
// vertices are shared, so a field that is positive on the grid's border gives a watertight surface.
TriangleMesh MeshZeroLevelSet(const VoxelGrid<float>& field);

// Keeps the connected component with the most faces (and the vertices it uses); returns how many were dropped.
int KeepLargestComponent(TriangleMesh* mesh);

}  // namespace ddvnb
