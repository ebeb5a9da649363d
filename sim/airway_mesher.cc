#include "sim/airway_mesher.h"

#include <chrono>
#include <cmath>
#include <numeric>
#include <unordered_map>

#include "core/config.h"
#include "core/error.h"
#include "sim/mesh_simplifier.h"

namespace ddvnb {
namespace {

// Polynomial smooth minimum: equals min(a, b) when |a - b| >= k.
float SmoothMin(float a, float b, float k) {
  if (k <= 0) return std::min(a, b);
  const float h = std::max(k - std::abs(a - b), 0.0f) / k;
  return std::min(a, b) - h * h * k * 0.25f;
}

struct Grid {
  Eigen::Vector3d origin;
  double voxel = 0;
  int nx = 0, ny = 0, nz = 0;
  std::vector<float> value;
  int64_t Index(int x, int y, int z) const { return (int64_t(z) * ny + y) * nx + x; }
  Eigen::Vector3d Point(int x, int y, int z) const { return origin + voxel * Eigen::Vector3d(x, y, z); }
};

Grid SampleDistanceField(const AirwayTree& tree, const AirwayMesherOptions& options) {
  Eigen::AlignedBox3d bounds;
  double max_radius = 0;
  for (const Branch& b : tree.branches) {
    bounds.extend(b.start_mm);
    bounds.extend(b.end_mm);
    max_radius = std::max(max_radius, b.radius_mm);
  }
  const double margin = max_radius + options.blend_mm + 3 * options.voxel_mm;
  Grid grid;
  grid.voxel = options.voxel_mm;
  grid.origin = bounds.min() - Eigen::Vector3d::Constant(margin);
  const Eigen::Vector3d extent = bounds.sizes() + Eigen::Vector3d::Constant(2 * margin);
  grid.nx = int(std::ceil(extent.x() / grid.voxel)) + 1;
  grid.ny = int(std::ceil(extent.y() / grid.voxel)) + 1;
  grid.nz = int(std::ceil(extent.z() / grid.voxel)) + 1;
  if (double(grid.nx) * grid.ny * grid.nz > 4e8)
    throw Error(Cat("mesher: grid of ", grid.nx, "x", grid.ny, "x", grid.nz, " voxels is too large; raise voxel_mm"));
  // Outside the narrow band around every capsule the field only needs its sign (outside).
  const float band = float(options.blend_mm + 2 * grid.voxel);
  grid.value.assign(size_t(grid.nx) * grid.ny * grid.nz, band);
  const float k = float(options.blend_mm);
  for (const Branch& b : tree.branches) {
    // The flattened trachea is its capsule intersected with the half-space in front of the posterior wall.
    const bool flat_back = b.parent < 0 && options.trachea_flattening > 0;
    const Eigen::Vector3d axis = b.Direction();
    const Eigen::Vector3d posterior = (Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitY().dot(axis) * axis).normalized();
    const double wall_mm = (1 - options.trachea_flattening) * b.radius_mm;
    const double reach = b.radius_mm + band;
    Eigen::AlignedBox3d box(b.start_mm.cwiseMin(b.end_mm), b.start_mm.cwiseMax(b.end_mm));
    box.min().array() -= reach;
    box.max().array() += reach;
    const Eigen::Vector3i lo = ((box.min() - grid.origin) / grid.voxel).array().floor().cast<int>().max(0);
    const Eigen::Vector3i hi = ((box.max() - grid.origin) / grid.voxel)
                                   .array()
                                   .ceil()
                                   .cast<int>()
                                   .min(Eigen::Array3i(grid.nx - 1, grid.ny - 1, grid.nz - 1));
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int x = lo.x(); x <= hi.x(); ++x) {
          const Eigen::Vector3d p = grid.Point(x, y, z);
          double distance = DistanceToSegment(p, b.start_mm, b.end_mm) - b.radius_mm;
          if (flat_back) distance = std::max(distance, posterior.dot(p - b.start_mm) - wall_mm);
          const float d = float(distance);
          if (d > band) continue;
          float& v = grid.value[grid.Index(x, y, z)];
          v = SmoothMin(v, d, k);
        }
  }
  // No sample exactly on the surface, so every surface vertex lies strictly inside a grid edge.
  for (float& v : grid.value)
    if (std::abs(v) < 1e-6f) v = 1e-6f;
  return grid;
}

// The six Kuhn tetrahedra of a cube (corner bits: x = 1, y = 2, z = 4), all sharing the 0-7 diagonal; the same
// split in every cube makes the tetrahedra conforming, so shared edges give a crack-free surface.
constexpr int kTetrahedra[6][4] = {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7}, {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}};

class TetMesher {
 public:
  explicit TetMesher(const Grid& grid) : grid_(grid) {}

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
      values[c] = grid_.value[grid_.Index(x + (c & 1), y + ((c >> 1) & 1), z + ((c >> 2) & 1))];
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

  const Grid& grid_;
  TriangleMesh mesh_;
  std::unordered_map<uint64_t, int> index_of_;
};

// Keeps the connected component with the most faces; returns how many components were dropped.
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

}  // namespace

void AirwayMesherOptions::Check(const std::string& context) const {
  CheckOption(voxel_mm >= 0.05 && voxel_mm <= 5, context, "voxel_mm", "must be in [0.05, 5]", voxel_mm);
  CheckOption(blend_mm >= 0, context, "blend_mm", "must be >= 0", blend_mm);
  CheckOption(simplify_error_mm >= 0 && simplify_error_mm <= voxel_mm, context, "simplify_error_mm",
              "must be in [0, voxel_mm]", simplify_error_mm);
  CheckOption(trachea_flattening >= 0 && trachea_flattening <= 0.5, context, "trachea_flattening",
              "must be in [0, 0.5]", trachea_flattening);
}

AirwayMesherOptions ReadAirwayMesherOptions(const ConfigReader& section) {
  AirwayMesherOptions o;
  o.voxel_mm = section.Get<double>("voxel_mm", o.voxel_mm);
  o.blend_mm = section.Get<double>("blend_mm", o.blend_mm);
  o.simplify_error_mm = section.Get<double>("simplify_error_mm", o.simplify_error_mm);
  o.trachea_flattening = section.Get<double>("trachea_flattening", o.trachea_flattening);
  o.Check(section.source());
  return o;
}

std::string AirwayMesherSummary::BriefReport() const {
  return Cat("mesher: grid ", grid_x, "x", grid_y, "x", grid_z, ", ", vertices, " vertices, ", faces, " faces (",
             faces_before_simplification, " before simplification), ",
             dropped_components, " stray components dropped, ", seconds, " s");
}

TriangleMesh MeshAirway(const AirwayTree& tree, const AirwayMesherOptions& options, AirwayMesherSummary* summary) {
  options.Check();
  tree.Check("airway");
  const auto start = std::chrono::steady_clock::now();
  const Grid grid = SampleDistanceField(tree, options);
  TriangleMesh mesh = TetMesher(grid).Run();
  const int dropped = KeepLargestComponent(&mesh);
  if (mesh.faces.empty()) throw Error("mesher: the airway produced no surface (branches thinner than a voxel?)");
  const int marched_faces = static_cast<int>(mesh.faces.size());
  if (options.simplify_error_mm > 0) {
    SimplifyOptions simplify;
    simplify.max_error_mm = options.simplify_error_mm;
    SimplifyMesh(&mesh, simplify);
  }
  if (summary) {
    summary->grid_x = grid.nx;
    summary->grid_y = grid.ny;
    summary->grid_z = grid.nz;
    summary->vertices = static_cast<int>(mesh.vertices.size());
    summary->faces = static_cast<int>(mesh.faces.size());
    summary->dropped_components = dropped;
    summary->faces_before_simplification = marched_faces;
    summary->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return mesh;
}

}  // namespace ddvnb
