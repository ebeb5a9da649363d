#include "sim/triangle_mesh.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <unordered_map>

#include <Eigen/Geometry>

#include "core/error.h"

namespace ddvnb {

Eigen::AlignedBox3f TriangleMesh::Bounds() const {
  Eigen::AlignedBox3f box;
  for (const Eigen::Vector3f& v : vertices) box.extend(v);
  return box;
}

std::vector<Eigen::Vector3f> TriangleMesh::VertexNormals() const {
  std::vector<Eigen::Vector3f> normals(vertices.size(), Eigen::Vector3f::Zero());
  for (const Eigen::Vector3i& f : faces) {
    // The cross product's length is twice the area: the weights come with it.
    const Eigen::Vector3f n = (vertices[f[1]] - vertices[f[0]]).cross(vertices[f[2]] - vertices[f[0]]);
    for (int k = 0; k < 3; ++k) normals[f[k]] += n;
  }
  for (Eigen::Vector3f& n : normals) {
    const float length = n.norm();
    n = length > 1e-12f ? Eigen::Vector3f(n / length) : Eigen::Vector3f::Zero();
  }
  return normals;
}

void TriangleMesh::Check(const std::string& source) const {
  if (faces.empty()) throw Error(Cat(source, ": mesh has no faces"));
  for (size_t i = 0; i < vertices.size(); ++i)
    if (!vertices[i].allFinite()) throw Error(Cat(source, ": vertex ", i, " is not finite"));
  const int n = static_cast<int>(vertices.size());
  for (size_t i = 0; i < faces.size(); ++i)
    for (int k = 0; k < 3; ++k)
      if (faces[i][k] < 0 || faces[i][k] >= n)
        throw Error(Cat(source, ": face ", i, " indexes vertex ", faces[i][k], " of ", n));
}

std::string MeshTopology::BriefReport() const {
  return Cat(Watertight() ? "watertight" : "open", ", ", Manifold() ? "manifold" : "non-manifold",
             " (boundary edges ", boundary_edges, ", non-manifold edges ", non_manifold_edges, ", misoriented ",
             misoriented_edges, ", non-manifold vertices ", non_manifold_vertices, ", degenerate faces ",
             degenerate_faces, ", Euler characteristic ", euler_characteristic, ")");
}

MeshTopology AnalyzeTopology(const TriangleMesh& mesh) {
  MeshTopology topology;
  // Directed edge counts keyed by (min, max) with the traversal sign.
  struct EdgeUse { int forward = 0, backward = 0; };
  std::unordered_map<uint64_t, EdgeUse> edges;
  edges.reserve(mesh.faces.size() * 2);
  const auto key = [](int a, int b) { return (uint64_t(std::min(a, b)) << 32) | uint32_t(std::max(a, b)); };
  for (const Eigen::Vector3i& f : mesh.faces) {
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) {
      ++topology.degenerate_faces;
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      const int a = f[k], b = f[(k + 1) % 3];
      EdgeUse& use = edges[key(a, b)];
      (a < b ? use.forward : use.backward)++;
    }
  }
  for (const auto& [k, use] : edges) {
    const int count = use.forward + use.backward;
    if (count == 1) ++topology.boundary_edges;
    if (count > 2) ++topology.non_manifold_edges;
    if (count == 2 && use.forward != 1) ++topology.misoriented_edges;
  }

  // A vertex is manifold when the faces around it are connected through shared edges into one fan.
  std::vector<std::vector<int>> faces_of(mesh.vertices.size());
  for (int i = 0; i < static_cast<int>(mesh.faces.size()); ++i)
    for (int k = 0; k < 3; ++k) faces_of[mesh.faces[i][k]].push_back(i);
  int used_vertices = 0;
  for (size_t v = 0; v < faces_of.size(); ++v) {
    const std::vector<int>& around = faces_of[v];
    if (around.empty()) continue;
    ++used_vertices;
    // Union-find over the faces around v, joined when they share an edge through v.
    std::vector<int> parent(around.size());
    std::iota(parent.begin(), parent.end(), 0);
    std::function<int(int)> find = [&](int i) { return parent[i] == i ? i : parent[i] = find(parent[i]); };
    std::unordered_map<int, int> first_face_with_neighbor;
    for (size_t i = 0; i < around.size(); ++i) {
      const Eigen::Vector3i& f = mesh.faces[around[i]];
      for (int k = 0; k < 3; ++k) {
        const int other = f[k];
        if (other == static_cast<int>(v)) continue;
        const auto [it, inserted] = first_face_with_neighbor.emplace(other, static_cast<int>(i));
        if (!inserted) parent[find(static_cast<int>(i))] = find(it->second);
      }
    }
    int fans = 0;
    for (size_t i = 0; i < around.size(); ++i) fans += find(static_cast<int>(i)) == static_cast<int>(i);
    if (fans > 1) ++topology.non_manifold_vertices;
  }
  topology.euler_characteristic =
      used_vertices - static_cast<int>(edges.size()) + static_cast<int>(mesh.faces.size()) - topology.degenerate_faces;
  return topology;
}

}  // namespace ddvnb
