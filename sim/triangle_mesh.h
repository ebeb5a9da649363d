#pragma once
// An indexed triangle mesh in world millimetres with shared vertices, and the checks a surface must pass
// before anything renders it.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ddvnb {

struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;  // mm
  std::vector<Eigen::Vector3i> faces;     // indices into vertices

  Eigen::AlignedBox3f Bounds() const;
  // Per vertex, the area-weighted mean of its faces' normals (as the faces wind), unit length; zero where they
  // cancel (a vertex of no face, or of faces wound against each other). What smooth shading interpolates.
  std::vector<Eigen::Vector3f> VertexNormals() const;
  // Throws Error("<source>: ...") for no faces, non-finite vertices or out-of-range indices.
  void Check(const std::string& source) const;
};

struct MeshTopology {
  int boundary_edges = 0;         // edges used by one face
  int non_manifold_edges = 0;     // edges used by three or more faces
  int misoriented_edges = 0;      // edges whose two faces traverse them the same way
  int non_manifold_vertices = 0;  // vertices whose faces form more than one fan
  int degenerate_faces = 0;       // faces with a repeated index
  int euler_characteristic = 0;   // V - E + F (2 for a closed sphere-like surface)
  bool Watertight() const { return boundary_edges == 0 && non_manifold_edges == 0; }
  bool Manifold() const { return Watertight() && non_manifold_vertices == 0 && degenerate_faces == 0; }
  std::string BriefReport() const;
};

MeshTopology AnalyzeTopology(const TriangleMesh& mesh);

}  // namespace ddvnb
