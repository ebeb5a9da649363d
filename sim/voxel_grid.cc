#include "sim/voxel_grid.h"

#include <numeric>
#include <unordered_map>

namespace ddvnb {
namespace {

// The six Kuhn tetrahedra of a cube (corner bits: x = 1, y = 2, z = 4), all sharing the 0-7 diagonal; the same
// split in every cube makes the tetrahedra conforming, so shared edges give a crack-free surface.
constexpr int kTetrahedra[6][4] = {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7}, {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}};

class TetMesher {
 public:
  explicit TetMesher(const VoxelGrid<float>& grid) : grid_(grid) {}

  TriangleMesh Run() {
    for (int z = 0; z + 1 < grid_.nz; ++z)
      for (int y = 0; y + 1 < grid_.ny; ++y)
        for (int x = 0; x + 1 < grid_.nx; ++x) Cube(x, y, z);
    return std::move(mesh_);
  }

 private:
  void Cube(int x, int y, int z) {
    float values[8];
    bool any_inside = false, any_outside = false;
    for (int c = 0; c < 8; ++c) {
      values[c] = grid_.values[grid_.Index(x + (c & 1), y + ((c >> 1) & 1), z + ((c >> 2) & 1))];
      (values[c] < 0 ? any_inside : any_outside) = true;
    }
    if (!any_inside || !any_outside) return;
    for (const auto& tet : kTetrahedra) Tetrahedron(x, y, z, tet, values);
  }

  void Tetrahedron(int x, int y, int z, const int tet[4], const float values[8]) {
    int inside[4], outside[4], n_in = 0, n_out = 0;
    for (int i = 0; i < 4; ++i) (values[tet[i]] < 0 ? inside[n_in++] : outside[n_out++]) = tet[i];
    if (n_in == 0 || n_out == 0) return;
    // Each surface vertex sits on an (inside, outside) corner edge.
    using Edge = std::pair<int, int>;
    const auto emit = [&](Edge a, Edge b, Edge c) { Emit(x, y, z, a, b, c, values); };
    if (n_in == 1) {
      emit({inside[0], outside[0]}, {inside[0], outside[1]}, {inside[0], outside[2]});
    } else if (n_in == 3) {
      emit({inside[0], outside[0]}, {inside[1], outside[0]}, {inside[2], outside[0]});
    } else {
      const Edge a{inside[0], outside[0]}, b{inside[0], outside[1]}, c{inside[1], outside[1]}, d{inside[1], outside[0]};
      emit(a, b, c);
      emit(a, c, d);
    }
  }

  Eigen::Vector3d Corner(int x, int y, int z, int c) const {
    return grid_.Point(x + (c & 1), y + ((c >> 1) & 1), z + ((c >> 2) & 1));
  }

  // Orients the triangle so its normal points from the inside (lumen) to the outside. The test uses the edges'
  // midpoints: the same orientation as the interpolated triangle, but never degenerate, so slivers orient right.
  void Emit(int x, int y, int z, std::pair<int, int> a, std::pair<int, int> b, std::pair<int, int> c,
            const float values[8]) {
    const auto mid = [&](std::pair<int, int> e) -> Eigen::Vector3d { return 0.5 * (Corner(x, y, z, e.first) + Corner(x, y, z, e.second)); };
    const Eigen::Vector3d ma = mid(a), normal = (mid(b) - ma).cross(mid(c) - ma);
    const Eigen::Vector3d outward = Corner(x, y, z, a.second) - Corner(x, y, z, a.first);
    int ia = EdgeVertex(x, y, z, a.first, a.second, values), ib = EdgeVertex(x, y, z, b.first, b.second, values),
        ic = EdgeVertex(x, y, z, c.first, c.second, values);
    if (normal.dot(outward) < 0) std::swap(ib, ic);
    mesh_.faces.emplace_back(ia, ib, ic);
  }

  // The surface vertex on the edge between corners a and b, shared by every tetrahedron that uses the edge. Every
  // Kuhn edge joins a grid point to one with each coordinate equal or one larger: key = (point, offset code).
  int EdgeVertex(int x, int y, int z, int a, int b, const float values[8]) {
    const int lo = a & b, hi = a | b;  // for Kuhn edges one corner's bits contain the other's
    const int64_t point = grid_.Index(x + (lo & 1), y + ((lo >> 1) & 1), z + ((lo >> 2) & 1));
    const uint64_t key = uint64_t(point) * 8 + uint64_t(hi ^ lo);
    const auto [it, inserted] = index_of_.emplace(key, static_cast<int>(mesh_.vertices.size()));
    if (inserted) {
      const double t = values[a] / double(values[a] - values[b]);
      mesh_.vertices.push_back((Corner(x, y, z, a) + t * (Corner(x, y, z, b) - Corner(x, y, z, a))).cast<float>());
    }
    return it->second;
  }

  const VoxelGrid<float>& grid_;
  TriangleMesh mesh_;
  std::unordered_map<uint64_t, int> index_of_;
};

}  // namespace

TriangleMesh MeshZeroLevelSet(const VoxelGrid<float>& field) { return TetMesher(field).Run(); }

int KeepLargestComponent(TriangleMesh* mesh) {
  std::vector<int> parent(mesh->vertices.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (const Eigen::Vector3i& f : mesh->faces) {
    parent[find(f[1])] = find(f[0]);
    parent[find(f[2])] = find(f[0]);
  }
  std::unordered_map<int, int> faces_in;
  for (const Eigen::Vector3i& f : mesh->faces) ++faces_in[find(f[0])];
  int best = -1, best_count = -1;
  for (const auto& [root, count] : faces_in)
    if (count > best_count) best = root, best_count = count;
  std::vector<int> remap(mesh->vertices.size(), -1);
  TriangleMesh kept;
  for (const Eigen::Vector3i& f : mesh->faces) {
    if (find(f[0]) != best) continue;
    Eigen::Vector3i g;
    for (int k = 0; k < 3; ++k) {
      if (remap[f[k]] < 0) {
        remap[f[k]] = static_cast<int>(kept.vertices.size());
        kept.vertices.push_back(mesh->vertices[f[k]]);
      }
      g[k] = remap[f[k]];
    }
    kept.faces.push_back(g);
  }
  *mesh = std::move(kept);
  return static_cast<int>(faces_in.size()) - 1;
}


}  // namespace ddvnb
