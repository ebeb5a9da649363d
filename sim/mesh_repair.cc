#include "sim/mesh_repair.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <queue>
#include <set>
#include <unordered_map>

#include "core/config.h"
#include "core/error.h"
#include "sim/voxel_grid.h"

namespace ddvnb {
namespace {

uint64_t EdgeKey(int a, int b) { return uint64_t(uint32_t(std::min(a, b))) << 32 | uint32_t(std::max(a, b)); }

// Merges vertices that round to the same point of a `tolerance` lattice; returns how many were merged.
int WeldWithin(TriangleMesh* mesh, double tolerance) {
  std::map<std::array<int64_t, 3>, int> index_of;
  std::vector<Eigen::Vector3f> vertices;
  std::vector<int> remap(mesh->vertices.size());
  for (size_t i = 0; i < mesh->vertices.size(); ++i) {
    const Eigen::Vector3f& p = mesh->vertices[i];
    const std::array<int64_t, 3> key = {std::llround(p.x() / tolerance), std::llround(p.y() / tolerance),
                                        std::llround(p.z() / tolerance)};
    const auto [it, inserted] = index_of.emplace(key, static_cast<int>(vertices.size()));
    if (inserted) vertices.push_back(p);
    remap[i] = it->second;
  }
  for (Eigen::Vector3i& f : mesh->faces)
    for (int k = 0; k < 3; ++k) f[k] = remap[f[k]];
  const int welded = static_cast<int>(mesh->vertices.size() - vertices.size());
  mesh->vertices = std::move(vertices);
  return welded;
}

// Drops faces with a repeated vertex or no area, and every repeat of a face (whatever its orientation).
void DropBadFaces(TriangleMesh* mesh, MeshRepairSummary* summary) {
  std::set<std::array<int, 3>> seen;
  std::vector<Eigen::Vector3i> kept;
  for (const Eigen::Vector3i& f : mesh->faces) {
    const Eigen::Vector3f &a = mesh->vertices[f[0]], &b = mesh->vertices[f[1]], &c = mesh->vertices[f[2]];
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2] || !((b - a).cross(c - a).squaredNorm() > 0)) {
      ++summary->degenerate_faces;
      continue;
    }
    std::array<int, 3> sorted = {f[0], f[1], f[2]};
    std::sort(sorted.begin(), sorted.end());
    if (!seen.insert(sorted).second) {
      ++summary->duplicate_faces;
      continue;
    }
    kept.push_back(f);
  }
  mesh->faces = std::move(kept);
}

// Whether face f traverses the edge a -> b (rather than b -> a).
bool Traverses(const Eigen::Vector3i& f, int a, int b) {
  for (int k = 0; k < 3; ++k)
    if (f[k] == a && f[(k + 1) % 3] == b) return true;
  return false;
}

// Flips faces so that neighbours across every manifold edge traverse it in opposite directions (breadth first
// from each component's first face); returns how many were flipped.
int OrientConsistently(TriangleMesh* mesh) {
  std::unordered_map<uint64_t, std::vector<int>> faces_of_edge;
  for (int i = 0; i < static_cast<int>(mesh->faces.size()); ++i)
    for (int k = 0; k < 3; ++k) faces_of_edge[EdgeKey(mesh->faces[i][k], mesh->faces[i][(k + 1) % 3])].push_back(i);
  std::vector<char> visited(mesh->faces.size(), 0);
  int flipped = 0;
  for (size_t seed = 0; seed < mesh->faces.size(); ++seed) {
    if (visited[seed]) continue;
    visited[seed] = 1;
    std::queue<int> queue;
    queue.push(int(seed));
    while (!queue.empty()) {
      const Eigen::Vector3i f = mesh->faces[queue.front()];
      queue.pop();
      for (int k = 0; k < 3; ++k) {
        const int a = f[k], b = f[(k + 1) % 3];
        const std::vector<int>& shared = faces_of_edge[EdgeKey(a, b)];
        if (shared.size() != 2) continue;  // a boundary or a non-manifold edge carries no orientation
        for (int g : shared) {
          if (visited[g]) continue;
          visited[g] = 1;
          if (Traverses(mesh->faces[g], a, b)) {
            std::swap(mesh->faces[g][1], mesh->faces[g][2]);
            ++flipped;
          }
          queue.push(g);
        }
      }
    }
  }
  return flipped;
}

// Closes every loop of boundary edges with a fan around the loop's centroid, oriented as its neighbours.
void CapHoles(TriangleMesh* mesh, MeshRepairSummary* summary) {
  std::unordered_map<uint64_t, int> uses;
  for (const Eigen::Vector3i& f : mesh->faces)
    for (int k = 0; k < 3; ++k) ++uses[EdgeKey(f[k], f[(k + 1) % 3])];
  // A boundary edge a -> b as its one face traverses it; the cap traverses it b -> a.
  std::unordered_multimap<int, int> next_of;
  for (const Eigen::Vector3i& f : mesh->faces)
    for (int k = 0; k < 3; ++k)
      if (uses[EdgeKey(f[k], f[(k + 1) % 3])] == 1) next_of.emplace(f[k], f[(k + 1) % 3]);
  while (!next_of.empty()) {
    std::vector<int> loop = {next_of.begin()->first};
    for (;;) {
      const auto it = next_of.find(loop.back());
      if (it == next_of.end()) break;
      const int next = it->second;
      next_of.erase(it);
      if (next == loop.front()) break;
      loop.push_back(next);
    }
    if (loop.size() < 3) continue;  // a dangling edge of a non-manifold vertex: nothing to close
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int v : loop) centroid += mesh->vertices[v].cast<double>();
    centroid /= double(loop.size());
    double widest = 0;
    for (int v : loop) widest = std::max(widest, 2 * (mesh->vertices[v].cast<double>() - centroid).norm());
    const int c = static_cast<int>(mesh->vertices.size());
    mesh->vertices.push_back(centroid.cast<float>());
    for (size_t i = 0; i < loop.size(); ++i) mesh->faces.emplace_back(loop[(i + 1) % loop.size()], loop[i], c);
    ++summary->holes_capped;
    summary->largest_hole_mm = std::max(summary->largest_hole_mm, widest);
  }
}

}  // namespace

void MeshRepairOptions::Check(const std::string& context) const {
  CheckOption(weld_tolerance_mm > 0 && weld_tolerance_mm <= 0.1, context, "weld_tolerance_mm", "must be in (0, 0.1]",
              weld_tolerance_mm);
}

std::string MeshRepairSummary::BriefReport() const {
  return Cat("repair: ", welded_vertices, " vertices welded, ", degenerate_faces, " degenerate and ", duplicate_faces,
             " duplicate faces dropped, ", dropped_components, " islands dropped (", dropped_component_faces,
             " faces), ", flipped_faces, " faces flipped, ", holes_capped, " holes capped (widest ", largest_hole_mm,
             " mm); ", topology.BriefReport());
}

double SignedVolume(const TriangleMesh& mesh) {
  double volume = 0;
  for (const Eigen::Vector3i& f : mesh.faces)
    volume += mesh.vertices[f[0]].cast<double>().dot(
        mesh.vertices[f[1]].cast<double>().cross(mesh.vertices[f[2]].cast<double>()));
  return volume / 6;
}

MeshRepairSummary RepairMesh(TriangleMesh* mesh, const MeshRepairOptions& options, const std::string& source) {
  options.Check();
  mesh->Check(source);
  MeshRepairSummary summary;
  summary.welded_vertices = WeldWithin(mesh, options.weld_tolerance_mm);
  DropBadFaces(mesh, &summary);
  if (mesh->faces.empty()) throw Error(Cat(source, ": every face is degenerate"));
  const size_t faces_before = mesh->faces.size();
  summary.dropped_components = KeepLargestComponent(mesh);
  summary.dropped_component_faces = static_cast<int>(faces_before - mesh->faces.size());
  summary.flipped_faces = OrientConsistently(mesh);
  CapHoles(mesh, &summary);
  if (SignedVolume(*mesh) < 0) {
    for (Eigen::Vector3i& f : mesh->faces) std::swap(f[1], f[2]);
    summary.flipped_faces = static_cast<int>(mesh->faces.size()) - summary.flipped_faces;
  }
  summary.topology = AnalyzeTopology(*mesh);
  const int edges = static_cast<int>(mesh->vertices.size()) + static_cast<int>(mesh->faces.size()) -
                    summary.topology.euler_characteristic;
  if (summary.topology.non_manifold_edges > 0.01 * std::max(edges, 1))
    throw Error(Cat(source, ": the surface is non-manifold beyond repair (", summary.topology.non_manifold_edges,
                    " of ", edges, " edges shared by three or more faces)"));
  return summary;
}

}  // namespace ddvnb
