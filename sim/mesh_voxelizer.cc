#include "sim/mesh_voxelizer.h"

#include <algorithm>
#include <cmath>

namespace ddvnb {
namespace {

// Column sample points sit a small irrational offset off the lattice, so that no vertex or edge of a mesh made
// on a grid passes exactly through one and is counted twice or never.
constexpr double kSampleOffset[2] = {1.1e-3 * M_SQRT2, 1.3e-3 * M_PI};

// Adds axis `a`'s verdict to the votes: each column along `a` through the grid's voxel centres is crossed by
// the surface at some heights; between the first and second, the third and fourth, ... lies inside.
void VoteAlongAxis(const TriangleMesh& mesh, int a, VoxelGrid<uint8_t>* inside_votes, VoxelGrid<uint8_t>* votes) {
  const VoxelGrid<uint8_t>& grid = *votes;
  const int b = (a + 1) % 3, c = (a + 2) % 3;
  const int n[3] = {grid.nx, grid.ny, grid.nz};
  std::vector<std::pair<int64_t, float>> crossings;  // (column, height along a in voxels)
  for (const Eigen::Vector3i& f : mesh.faces) {
    Eigen::Vector3d u[3];
    for (int k = 0; k < 3; ++k) u[k] = (mesh.vertices[f[k]].cast<double>() - grid.origin_mm) / grid.voxel_mm;
    const double lo_b = std::min({u[0][b], u[1][b], u[2][b]}), hi_b = std::max({u[0][b], u[1][b], u[2][b]});
    const double lo_c = std::min({u[0][c], u[1][c], u[2][c]}), hi_c = std::max({u[0][c], u[1][c], u[2][c]});
    const double area = (u[1][b] - u[0][b]) * (u[2][c] - u[0][c]) - (u[2][b] - u[0][b]) * (u[1][c] - u[0][c]);
    if (area == 0) continue;  // edge-on: its neighbours are crossed instead
    for (int j = std::max(0, int(std::ceil(lo_b - kSampleOffset[0]))); j < n[b] && j + kSampleOffset[0] <= hi_b; ++j)
      for (int k = std::max(0, int(std::ceil(lo_c - kSampleOffset[1]))); k < n[c] && k + kSampleOffset[1] <= hi_c;
           ++k) {
        const double pb = j + kSampleOffset[0], pc = k + kSampleOffset[1];
        double w[3];
        for (int e = 0; e < 3; ++e) {
          const Eigen::Vector3d &p = u[(e + 1) % 3], &q = u[(e + 2) % 3];
          w[e] = ((q[b] - p[b]) * (pc - p[c]) - (q[c] - p[c]) * (pb - p[b])) / area;
        }
        if (w[0] < 0 || w[1] < 0 || w[2] < 0) continue;
        crossings.emplace_back(int64_t(k) * n[b] + j, float(w[0] * u[0][a] + w[1] * u[1][a] + w[2] * u[2][a]));
      }
  }
  std::sort(crossings.begin(), crossings.end());
  const auto voxel = [&](int64_t column, int i) {
    int index[3];
    index[a] = i;
    index[b] = int(column % n[b]);
    index[c] = int(column / n[b]);
    return grid.Index(index[0], index[1], index[2]);
  };
  for (size_t start = 0; start < crossings.size();) {
    size_t end = start;
    while (end < crossings.size() && crossings[end].first == crossings[start].first) ++end;
    const int64_t column = crossings[start].first;
    if ((end - start) % 2 == 0) {
      for (int i = 0; i < n[a]; ++i) ++votes->values[voxel(column, i)];
      for (size_t p = start; p < end; p += 2)
        for (int i = std::max(0, int(std::ceil(crossings[p].second)));
             i < n[a] && i <= crossings[p + 1].second; ++i)
          ++inside_votes->values[voxel(column, i)];
    }
    start = end;
  }
  // Columns no face crosses are outside, and vote so.
  std::vector<char> crossed(size_t(n[b]) * n[c], 0);
  for (const auto& crossing : crossings) crossed[crossing.first] = 1;
  for (int64_t column = 0; column < int64_t(crossed.size()); ++column)
    if (!crossed[column])
      for (int i = 0; i < n[a]; ++i) ++votes->values[voxel(column, i)];
}

}  // namespace

VoxelGrid<uint8_t> VoxelizeInside(const TriangleMesh& mesh, double voxel_mm, double margin_mm) {
  const Eigen::AlignedBox3f bounds = mesh.Bounds();
  VoxelGrid<uint8_t> votes;
  // 2e8 voxels (a 290 mm cube at 0.5 mm) bound what the centreline's grids take, ~18 bytes a voxel in all.
  votes.Cover(Eigen::AlignedBox3d(bounds.min().cast<double>(), bounds.max().cast<double>()), voxel_mm, margin_mm, 0,
              "voxelizer (raise the voxel size)", 2e8);
  VoxelGrid<uint8_t> inside = votes;
  for (int axis = 0; axis < 3; ++axis) VoteAlongAxis(mesh, axis, &inside, &votes);
  for (int64_t i = 0; i < inside.Size(); ++i) inside.values[i] = 2 * inside.values[i] > votes.values[i];
  return inside;
}

}  // namespace ddvnb
