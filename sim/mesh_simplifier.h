#pragma once
// Quadric-error edge-collapse simplification (Garland & Heckbert) that keeps a closed manifold closed and
// manifold: a collapse must pass the link condition and must not flip a face. Marching tetrahedra make many
// tiny triangles; simplification within a small geometric error makes the renderers several times faster.
#include <string>

#include "sim/triangle_mesh.h"

namespace ddvnb {

struct SimplifyOptions {
  double max_error_mm = 0.05;  // RMS distance of a merged vertex to the planes of the faces it replaces
  int target_faces = 0;        // stop early at this many faces (0: only the error bound stops)
  void Check(const std::string& context = "simplify") const;
};

struct SimplifySummary {
  int faces_before = 0, faces_after = 0, collapses = 0, rejected = 0;
  double seconds = 0;
  std::string BriefReport() const;
};

SimplifySummary SimplifyMesh(TriangleMesh* mesh, const SimplifyOptions& options);

}  // namespace ddvnb
