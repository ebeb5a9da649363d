#pragma once
// Branch tree -> one watertight, manifold lumen surface: the smooth union of the branches' capsules as a signed
// distance field on a voxel grid, meshed by marching tetrahedra (no ambiguous cases, so no cracks), then cleaned
// to its largest connected component and simplified within a small error (marching tetrahedra over-tessellate). Bifurcations are smooth by construction: no internal faces, no slits.
#include <string>

#include "sim/airway_tree.h"
#include "sim/triangle_mesh.h"

namespace ddvnb {

class ConfigReader;

struct AirwayMesherOptions {
  double voxel_mm = 0.5;   // grid resolution
  double blend_mm = 1.0;   // smooth-union radius at bifurcations
  double simplify_error_mm = 0.02;  // quadric-error simplification bound after meshing (0: keep every triangle)
  // The trachea's flat membranous posterior wall (AIRWAY-FACTS): the fraction of its radius cut off at the back
  // (PosteriorAxis: world +y in the generator's frame), so the wall lies (1 - f) r behind the axis. 0 keeps a
  // round tube, whose depth maps cannot show roll about the tube's axis; 0.2 is about the anatomy's D shape.
  double trachea_flattening = 0;
  void Check(const std::string& context = "mesher") const;
};

AirwayMesherOptions ReadAirwayMesherOptions(const ConfigReader& section);

struct AirwayMesherSummary {
  int grid_x = 0, grid_y = 0, grid_z = 0;
  int vertices = 0, faces = 0, dropped_components = 0;
  int faces_before_simplification = 0;
  double seconds = 0;
  std::string BriefReport() const;
};

TriangleMesh MeshAirway(const AirwayTree& tree, const AirwayMesherOptions& options,
                        AirwayMesherSummary* summary = nullptr);

}  // namespace ddvnb
