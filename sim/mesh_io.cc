#include "sim/mesh_io.h"

#include <cctype>
#include <cstring>
#include <map>
#include <sstream>
#include <unordered_map>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/image_io.h"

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

int PlyTypeBytes(const std::string& type) {
  static const std::map<std::string, int> kBytes = {
      {"char", 1},  {"uchar", 1},  {"int8", 1},  {"uint8", 1},  {"short", 2},   {"ushort", 2},  {"int16", 2},
      {"uint16", 2}, {"int", 4},   {"uint", 4},  {"int32", 4},  {"uint32", 4},  {"float", 4},   {"float32", 4},
      {"double", 8}, {"float64", 8}};
  const auto it = kBytes.find(type);
  return it == kBytes.end() ? 0 : it->second;
}

}  // namespace

void CheckPlyHeader(const std::string& bytes, const std::string& path) {
  const auto bad = [&](const std::string& why) { return Error(Cat(path, ": not a readable PLY file (", why, ")")); };
  if (bytes.compare(0, 3, "ply") != 0) throw bad("no 'ply' magic");
  const size_t end = bytes.find("end_header");
  if (end == std::string::npos) throw bad("no end_header");
  size_t body = bytes.find('\n', end);
  body = body == std::string::npos ? bytes.size() : body + 1;
  std::istringstream header(bytes.substr(0, end));
  std::string format;
  struct Element {
    std::string name;
    uint64_t count = 0;
    uint64_t min_bytes = 0, min_fields = 0;  // of one element: every scalar, and every list's count
  };
  std::vector<Element> elements;
  for (std::string line; std::getline(header, line);) {
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "format") {
      words >> format;
    } else if (keyword == "element") {
      Element element;
      std::string count;
      words >> element.name >> count;
      if (count.empty() || count.size() > 12 || count.find_first_not_of("0123456789") != std::string::npos)
        throw bad(Cat("element ", element.name, " has no count ('", count, "')"));
      element.count = std::stoull(count);
      elements.push_back(element);
    } else if (keyword == "property") {
      if (elements.empty()) throw bad("a property before any element");
      std::string type;
      words >> type;
      if (type == "list") words >> type;  // the list's count type: each element holds at least the count
      const int type_bytes = PlyTypeBytes(type);
      if (type_bytes == 0) throw bad(Cat("property of unknown type '", type, "'"));
      elements.back().min_bytes += type_bytes;
      elements.back().min_fields += 1;
    }
  }
  if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
    throw bad(Cat("format '", format, "'"));
  // The counts a header declares must fit in what follows it: a reader sized by them (50 M vertices declared in
  // a file of ten lines) would allocate and loop for minutes before it found the file short.
  uint64_t needed = 0;
  for (const Element& e : elements) needed += e.count * (format == "ascii" ? e.min_fields : e.min_bytes);
  uint64_t available = bytes.size() - body;
  if (format == "ascii") {  // fields are whitespace-separated words
    available = 0;
    bool in_word = false;
    for (size_t i = body; i < bytes.size(); ++i) {
      const bool space = std::isspace(static_cast<unsigned char>(bytes[i])) != 0;
      if (!space && !in_word) ++available;
      in_word = !space;
    }
  }
  if (needed > available) {
    std::string declared;
    for (const Element& e : elements) declared += Cat(declared.empty() ? "" : ", ", e.count, " ", e.name);
    throw Error(Cat(path, ": its header declares ", declared, " but the file holds too little data for them (",
                    format == "ascii" ? "values" : "bytes", ": ", available, " of at least ", needed,
                    "); truncated or not a mesh"));
  }
}

void CheckStlHeader(const std::string& bytes, const std::string& path) {
  // A binary STL is an 80-byte header, a triangle count and 50 bytes a triangle; anything else must be ASCII.
  uint32_t triangles = 0;
  if (bytes.size() >= 84) std::memcpy(&triangles, bytes.data() + 80, 4);
  if (bytes.size() >= 84 && 84 + 50 * uint64_t(triangles) == bytes.size()) return;
  const size_t first = bytes.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && bytes.compare(first, 5, "solid") == 0) return;
  if (bytes.size() < 84) throw Error(Cat(path, ": not a readable STL file (", bytes.size(), " bytes, no 'solid')"));
  throw Error(Cat(path, ": not a readable STL file (binary: its header declares ", triangles, " triangles, ",
                  84 + 50 * uint64_t(triangles), " bytes, but the file has ", bytes.size(), ")"));
}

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
  const std::string extension = LowercaseExtension(path);
  if (extension != ".ply" && extension != ".stl" && extension != ".obj")
    throw Error(Cat(path, ": a mesh must be STL, OBJ or PLY (.stl, .obj, .ply; got '", extension, "')"));
  constexpr unsigned kSteps = aiProcess_Triangulate | aiProcess_PreTransformVertices;
  Assimp::Importer importer;
  const aiScene* scene = nullptr;
  if (extension == ".obj") {
    scene = importer.ReadFile(path, kSteps);  // from disk: an OBJ may name material files beside it
  } else {
    // PLY and STL are read once: their header counts are checked on the bytes assimp then parses.
    const std::string bytes = ReadFile(path);
    if (extension == ".ply") CheckPlyHeader(bytes, path);
    if (extension == ".stl") CheckStlHeader(bytes, path);
    scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(), kSteps, extension.c_str() + 1);
  }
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
