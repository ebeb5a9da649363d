#include "sim/mesh_io.h"

#include <cstring>
#include <unordered_map>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "core/atomic_file.h"
#include "core/error.h"

namespace ddvnb {
namespace {

struct PositionHash {
  size_t operator()(const Eigen::Vector3f& p) const {
    uint32_t bits[3];
    std::memcpy(bits, p.data(), sizeof(bits));
    return (size_t(bits[0]) * 73856093u) ^ (size_t(bits[1]) * 19349663u) ^ (size_t(bits[2]) * 83492791u);
  }
};
struct PositionEqual {
  bool operator()(const Eigen::Vector3f& a, const Eigen::Vector3f& b) const { return a == b; }
};

}  // namespace

void WeldVertices(TriangleMesh* mesh) {
  std::unordered_map<Eigen::Vector3f, int, PositionHash, PositionEqual> index_of;
  std::vector<Eigen::Vector3f> vertices;
  std::vector<int> remap(mesh->vertices.size());
  for (size_t i = 0; i < mesh->vertices.size(); ++i) {
    const auto [it, inserted] = index_of.emplace(mesh->vertices[i], static_cast<int>(vertices.size()));
    if (inserted) vertices.push_back(mesh->vertices[i]);
    remap[i] = it->second;
  }
  std::vector<Eigen::Vector3i> faces;
  faces.reserve(mesh->faces.size());
  for (const Eigen::Vector3i& f : mesh->faces) {
    const Eigen::Vector3i g(remap[f[0]], remap[f[1]], remap[f[2]]);
    if (g[0] != g[1] && g[1] != g[2] && g[0] != g[2]) faces.push_back(g);
  }
  mesh->vertices = std::move(vertices);
  mesh->faces = std::move(faces);
}

TriangleMesh LoadMesh(const std::string& path) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_PreTransformVertices);
  if (!scene || !scene->mRootNode) throw Error(Cat(path, ": cannot load mesh (", importer.GetErrorString(), ")"));
  TriangleMesh mesh;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* part = scene->mMeshes[m];
    const int offset = static_cast<int>(mesh.vertices.size());
    for (unsigned v = 0; v < part->mNumVertices; ++v)
      mesh.vertices.emplace_back(part->mVertices[v].x, part->mVertices[v].y, part->mVertices[v].z);
    for (unsigned f = 0; f < part->mNumFaces; ++f) {
      const aiFace& face = part->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no surface
      mesh.faces.emplace_back(offset + int(face.mIndices[0]), offset + int(face.mIndices[1]),
                              offset + int(face.mIndices[2]));
    }
  }
  mesh.Check(path);  // before welding, so NaN vertices are reported as such
  WeldVertices(&mesh);
  mesh.Check(path);
  return mesh;
}

void SavePly(const TriangleMesh& mesh, const std::string& path) {
  mesh.Check(path);
  std::string bytes = Cat("ply\nformat binary_little_endian 1.0\ncomment ddvnb airway, world mm\nelement vertex ",
                          mesh.vertices.size(), "\nproperty float x\nproperty float y\nproperty float z\nelement face ",
                          mesh.faces.size(), "\nproperty list uchar int vertex_indices\nend_header\n");
  const size_t header = bytes.size();
  bytes.resize(header + mesh.vertices.size() * 12 + mesh.faces.size() * 13);
  char* out = bytes.data() + header;
  for (const Eigen::Vector3f& v : mesh.vertices) {
    std::memcpy(out, v.data(), 12);
    out += 12;
  }
  for (const Eigen::Vector3i& f : mesh.faces) {
    *out++ = 3;
    std::memcpy(out, f.data(), 12);
    out += 12;
  }
  WriteFileAtomically(path, bytes);
}

}  // namespace ddvnb
