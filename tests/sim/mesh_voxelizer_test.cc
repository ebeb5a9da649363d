#include "sim/mesh_voxelizer.h"

#include <random>

#include <gtest/gtest.h>

#include "sim/distance_transform.h"
#include "sim/mesh_repair.h"
#include "tests/sim/test_meshes.h"

namespace ddvnb {
namespace {

double InsideVolume(const VoxelGrid<uint8_t>& inside) {
  int64_t count = 0;
  for (uint8_t v : inside.values) count += v;
  return count * std::pow(inside.voxel_mm, 3);
}

// A closed tube: the open fixture with its ends capped.
TriangleMesh ClosedTube(double radius, double length) {
  TriangleMesh mesh = testing::Tube(radius, 0, length, 96, 4);
  RepairMesh(&mesh, MeshRepairOptions(), "tube");
  return mesh;
}

TEST(MeshVoxelizer, ACylindersVoxelsHoldItsVolume) {
  const VoxelGrid<uint8_t> inside = VoxelizeInside(ClosedTube(5, 40), 0.25, 1);
  EXPECT_NEAR(InsideVolume(inside), M_PI * 25 * 40, 0.02 * M_PI * 25 * 40);
  // The axis is inside, a point beyond the radius is not.
  EXPECT_EQ(inside.values[inside.Index(inside.Nearest({0, 0, 20}).x(), inside.Nearest({0, 0, 20}).y(),
                                       inside.Nearest({0, 0, 20}).z())], 1);
  const Eigen::Vector3i outside = inside.Nearest({5.6, 0, 20});
  EXPECT_EQ(inside.values[inside.Index(outside.x(), outside.y(), outside.z())], 0);
}

TEST(MeshVoxelizer, AHoleLeftOpenDoesNotFloodItsColumns) {
  TriangleMesh mesh = ClosedTube(5, 40);
  // Drop one cap's faces: the columns along z through it no longer pair up, and abstain.
  std::vector<Eigen::Vector3i> kept;
  for (const Eigen::Vector3i& f : mesh.faces)
    if (mesh.vertices[f[0]].z() > 0 || mesh.vertices[f[1]].z() > 0 || mesh.vertices[f[2]].z() > 0) kept.push_back(f);
  mesh.faces = kept;
  EXPECT_NEAR(InsideVolume(VoxelizeInside(mesh, 0.25, 1)), M_PI * 25 * 40, 0.03 * M_PI * 25 * 40);
}

TEST(DistanceTransform, MatchesTheNearestOutsideVoxelFoundByBruteForce) {
  VoxelGrid<uint8_t> mask;
  mask.nx = 13, mask.ny = 9, mask.nz = 7;
  mask.voxel_mm = 0.5;
  std::mt19937 rng(4);
  mask.values.resize(size_t(mask.Size()));
  for (uint8_t& v : mask.values) v = std::uniform_real_distribution<double>(0, 1)(rng) < 0.85;
  const VoxelGrid<float> distance = DistanceToOutside(mask);
  for (int z = 0; z < mask.nz; ++z)
    for (int y = 0; y < mask.ny; ++y)
      for (int x = 0; x < mask.nx; ++x) {
        if (!mask.values[mask.Index(x, y, z)]) {
          EXPECT_EQ(distance.values[mask.Index(x, y, z)], 0);
          continue;
        }
        // The grid's outside counts as zero: the nearest of those is one step past the nearest face.
        double best = 1 + std::min({x, y, z, mask.nx - 1 - x, mask.ny - 1 - y, mask.nz - 1 - z});
        for (int64_t i = 0; i < mask.Size(); ++i)
          if (!mask.values[i]) best = std::min(best, (mask.Voxel(i) - Eigen::Vector3i(x, y, z)).cast<double>().norm());
        EXPECT_NEAR(distance.values[mask.Index(x, y, z)], best * mask.voxel_mm, 1e-5) << x << "," << y << "," << z;
      }
}

}  // namespace
}  // namespace ddvnb
