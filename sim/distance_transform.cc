#include "sim/distance_transform.h"

#include <cmath>
#include <limits>

namespace ddvnb {
namespace {

// The squared distance transform of one line of samples f (0 at sources, infinity elsewhere), in place.
void Transform1d(std::vector<double>& f, std::vector<double>& d, std::vector<int>& v, std::vector<double>& z) {
  const int n = static_cast<int>(f.size());
  constexpr double kInf = std::numeric_limits<double>::infinity();
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] == kInf) continue;
    double s = -kInf;
    while (k >= 0) {
      s = ((f[q] + double(q) * q) - (f[v[k]] + double(v[k]) * v[k])) / (2.0 * (q - v[k]));
      if (s > z[k]) break;
      --k;
    }
    ++k;
    v[k] = q;
    z[k] = k == 0 ? -kInf : s;
    z[k + 1] = kInf;
  }
  if (k < 0) return;  // no source on this line: it stays infinite
  for (int q = 0, j = 0; q < n; ++q) {
    while (z[j + 1] < q) ++j;
    d[q] = double(q - v[j]) * (q - v[j]) + f[v[j]];
  }
  f.swap(d);
}

}  // namespace

VoxelGrid<float> DistanceToOutside(const VoxelGrid<uint8_t>& mask) {
  // Padding by one voxel of outside on every side makes the grid's border a source.
  const int n[3] = {mask.nx + 2, mask.ny + 2, mask.nz + 2};
  // Squared distances in voxels are integers (exact in float up to 2^24): half the memory of doubles.
  std::vector<float> squared(size_t(n[0]) * n[1] * n[2], 0);
  const auto at = [&](int x, int y, int z) -> float& { return squared[(size_t(z) * n[1] + y) * n[0] + x]; };
  for (int z = 0; z < mask.nz; ++z)
    for (int y = 0; y < mask.ny; ++y)
      for (int x = 0; x < mask.nx; ++x)
        if (mask.values[mask.Index(x, y, z)]) at(x + 1, y + 1, z + 1) = std::numeric_limits<float>::infinity();
  const int longest = std::max({n[0], n[1], n[2]});
  std::vector<double> f, d(longest), z(longest + 1);
  std::vector<int> v(longest);
  for (int axis = 0; axis < 3; ++axis) {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    f.resize(n[axis]);
    d.resize(n[axis]);
    int i[3];
    for (i[b] = 0; i[b] < n[b]; ++i[b])
      for (i[a] = 0; i[a] < n[a]; ++i[a]) {
        for (i[axis] = 0; i[axis] < n[axis]; ++i[axis]) f[i[axis]] = at(i[0], i[1], i[2]);
        Transform1d(f, d, v, z);
        for (i[axis] = 0; i[axis] < n[axis]; ++i[axis]) at(i[0], i[1], i[2]) = float(f[i[axis]]);
      }
  }
  VoxelGrid<float> distance;
  distance.origin_mm = mask.origin_mm;
  distance.voxel_mm = mask.voxel_mm;
  distance.nx = mask.nx, distance.ny = mask.ny, distance.nz = mask.nz;
  distance.values.assign(size_t(mask.Size()), 0.0f);
  for (int z = 0; z < mask.nz; ++z)
    for (int y = 0; y < mask.ny; ++y)
      for (int x = 0; x < mask.nx; ++x)
        distance.values[mask.Index(x, y, z)] = float(std::sqrt(at(x + 1, y + 1, z + 1)) * mask.voxel_mm);
  return distance;
}

}  // namespace ddvnb
