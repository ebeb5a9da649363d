#pragma once
// What a CT segmentation's surface needs before anything measures it: near-identical vertices welded,
// degenerate and repeated faces dropped, stray islands removed, faces oriented consistently and outwards (from
// the lumen into the wall, as the meshes the project writes), and open ends (the trachea cut by the scan, open
// branch ends) capped, so that the surface bounds a volume.
#include <string>

#include "sim/triangle_mesh.h"

namespace ddvnb {

struct MeshRepairOptions {
  // Vertices closer than this are one (STL and OBJ exporters repeat them per face, rounded).
  double weld_tolerance_mm = 1e-4;
  void Check(const std::string& context = "repair") const;
};

struct MeshRepairSummary {
  int welded_vertices = 0;
  int degenerate_faces = 0, duplicate_faces = 0;
  int dropped_components = 0, dropped_component_faces = 0;
  int flipped_faces = 0;      // turned to agree with their neighbours and to face outwards
  int holes_capped = 0;
  double largest_hole_mm = 0;  // the widest capped opening's diameter (the trachea's cut, usually)
  MeshTopology topology;       // after the repair
  std::string BriefReport() const;
};

// Repairs `mesh` in place. Throws Error naming `source` when no faces are left or the surface stays
// non-manifold beyond repair (more than 1 % of its edges shared by three or more faces).
MeshRepairSummary RepairMesh(TriangleMesh* mesh, const MeshRepairOptions& options, const std::string& source);

// The volume the surface bounds (mm^3): positive when its faces face outwards.
double SignedVolume(const TriangleMesh& mesh);

}  // namespace ddvnb
