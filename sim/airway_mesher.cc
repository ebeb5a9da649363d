#include "sim/airway_mesher.h"

#include <chrono>
#include <cmath>
#include <limits>

#include "core/config.h"
#include "core/error.h"
#include "sim/mesh_simplifier.h"
#include "sim/voxel_grid.h"

namespace ddvnb {
namespace {

// Polynomial smooth minimum: equals min(a, b) when |a - b| >= k.
float SmoothMin(float a, float b, float k) {
  if (k <= 0) return std::min(a, b);
  const float h = std::max(k - std::abs(a - b), 0.0f) / k;
  return std::min(a, b) - h * h * k * 0.25f;
}


VoxelGrid<float> SampleDistanceField(const AirwayTree& tree, const AirwayMesherOptions& options) {
  Eigen::AlignedBox3d bounds;
  double max_radius = 0;
  for (const Branch& b : tree.branches) {
    bounds.extend(b.start_mm);
    bounds.extend(b.end_mm);
    max_radius = std::max(max_radius, b.radius_mm);
  }
  const double margin = max_radius + options.blend_mm + 3 * options.voxel_mm;
  // Outside the narrow band around every capsule the field only needs its sign (outside).
  const float band = float(options.blend_mm + 2 * options.voxel_mm);
  VoxelGrid<float> grid;
  grid.Cover(bounds, options.voxel_mm, margin, band, "mesher (raise voxel_mm)");
  const float k = float(options.blend_mm);
  const Eigen::Vector3d back = PosteriorAxis(tree);
  for (const Branch& b : tree.branches) {
    // The flattened trachea is its capsule intersected with the half-space in front of the posterior wall.
    const bool flat_back = b.parent < 0 && options.trachea_flattening > 0;
    const Eigen::Vector3d axis = b.Direction();
    const Eigen::Vector3d posterior = (back - back.dot(axis) * axis).normalized();
    const double wall_mm = (1 - options.trachea_flattening) * b.radius_mm;
    // A curved branch is the plain union of its polyline's tapered pieces (a smooth one would bulge at every
    // joint), gathered in a box of its own before it joins the tree smoothly.
    const std::vector<CenterlinePoint> axis_points = b.AxisPoints();
    const auto voxel_box = [&](const Eigen::Vector3d& from, const Eigen::Vector3d& to, double reach) {
      Eigen::AlignedBox3d box(from.cwiseMin(to), from.cwiseMax(to));
      box.min().array() -= reach;
      box.max().array() += reach;
      const Eigen::Vector3i lo = ((box.min() - grid.origin_mm) / grid.voxel_mm).array().floor().cast<int>().max(0);
      const Eigen::Vector3i hi = ((box.max() - grid.origin_mm) / grid.voxel_mm)
                                     .array()
                                     .ceil()
                                     .cast<int>()
                                     .min(Eigen::Array3i(grid.nx - 1, grid.ny - 1, grid.nz - 1));
      return std::make_pair(lo, hi);
    };
    double widest = 0;
    Eigen::AlignedBox3d extent;
    for (const CenterlinePoint& point : axis_points) {
      widest = std::max(widest, point.radius_mm);
      extent.extend(point.position_mm);
    }
    // Named, not bound: a lambda below reads them (C++17 lambdas cannot capture structured bindings).
    const std::pair<Eigen::Vector3i, Eigen::Vector3i> range = voxel_box(extent.min(), extent.max(), widest + band);
    const Eigen::Vector3i lo = range.first, hi = range.second;
    const Eigen::Vector3i size = (hi - lo).array() + 1;
    std::vector<float> branch(size_t(size.prod()), std::numeric_limits<float>::infinity());
    const auto local = [&](int x, int y, int z) -> float& {
      return branch[(size_t(z - lo.z()) * size.y() + (y - lo.y())) * size.x() + (x - lo.x())];
    };
    for (size_t i = 1; i < axis_points.size(); ++i) {
      const CenterlinePoint &a = axis_points[i - 1], &c = axis_points[i];
      const auto [plo, phi] = voxel_box(a.position_mm, c.position_mm, std::max(a.radius_mm, c.radius_mm) + band);
      const Eigen::Vector3d ac = c.position_mm - a.position_mm;
      const double length2 = ac.squaredNorm();
      for (int z = plo.z(); z <= phi.z(); ++z)
        for (int y = plo.y(); y <= phi.y(); ++y)
          for (int x = plo.x(); x <= phi.x(); ++x) {
            const Eigen::Vector3d p = grid.Point(x, y, z);
            const double t = length2 > 0 ? std::clamp((p - a.position_mm).dot(ac) / length2, 0.0, 1.0) : 0.0;
            double distance = (p - (a.position_mm + t * ac)).norm() - ((1 - t) * a.radius_mm + t * c.radius_mm);
            if (flat_back) distance = std::max(distance, posterior.dot(p - b.start_mm) - wall_mm);
            float& d = local(x, y, z);
            d = std::min(d, float(distance));
          }
    }
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int x = lo.x(); x <= hi.x(); ++x) {
          const float d = local(x, y, z);
          if (d > band) continue;
          float& v = grid.values[grid.Index(x, y, z)];
          v = SmoothMin(v, d, k);
        }
  }
  // No sample exactly on the surface, so every surface vertex lies strictly inside a grid edge.
  for (float& v : grid.values)
    if (std::abs(v) < 1e-6f) v = 1e-6f;
  return grid;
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
  const VoxelGrid<float> grid = SampleDistanceField(tree, options);
  TriangleMesh mesh = MeshZeroLevelSet(grid);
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
