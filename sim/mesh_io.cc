#include "sim/mesh_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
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

struct PlyProperty {
  std::string name, type;  // a list's item type
  std::string count_type;  // a list's count type; empty for a scalar
};
struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;
  uint64_t MinBytes() const {  // of one element: every scalar, and every list's count
    uint64_t bytes = 0;
    for (const PlyProperty& p : properties) bytes += PlyTypeBytes(p.count_type.empty() ? p.type : p.count_type);
    return bytes;
  }
};
struct PlyHeader {
  std::string format;
  std::vector<PlyElement> elements;
  size_t body = 0;  // the first byte after end_header's line
};

PlyHeader ParsePlyHeader(const std::string& bytes, const std::string& path) {
  const auto bad = [&](const std::string& why) { return Error(Cat(path, ": not a readable PLY file (", why, ")")); };
  if (bytes.compare(0, 3, "ply") != 0) throw bad("no 'ply' magic");
  const size_t end = bytes.find("end_header");
  if (end == std::string::npos) throw bad("no end_header");
  PlyHeader ply;
  ply.body = bytes.find('\n', end);
  ply.body = ply.body == std::string::npos ? bytes.size() : ply.body + 1;
  std::istringstream header(bytes.substr(0, end));
  for (std::string line; std::getline(header, line);) {
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "format") {
      words >> ply.format;
    } else if (keyword == "element") {
      PlyElement element;
      std::string count;
      words >> element.name >> count;
      if (count.empty() || count.size() > 12 || count.find_first_not_of("0123456789") != std::string::npos)
        throw bad(Cat("element ", element.name, " has no count ('", count, "')"));
      element.count = std::stoull(count);
      ply.elements.push_back(element);
    } else if (keyword == "property") {
      if (ply.elements.empty()) throw bad("a property before any element");
      PlyProperty property;
      words >> property.type;
      if (property.type == "list") {
        property.count_type = "?";
        words >> property.count_type >> property.type;
        if (PlyTypeBytes(property.count_type) == 0) throw bad(Cat("list count of unknown type '", property.count_type, "'"));
      }
      words >> property.name;
      if (PlyTypeBytes(property.type) == 0) throw bad(Cat("property of unknown type '", property.type, "'"));
      ply.elements.back().properties.push_back(property);
    }
  }
  if (ply.format != "ascii" && ply.format != "binary_little_endian" && ply.format != "binary_big_endian")
    throw bad(Cat("format '", ply.format, "'"));
  return ply;
}

// The values of a PLY body one at a time, in the file's own encoding; running out is an Error naming the file.
class PlyValues {
 public:
  PlyValues(const std::string& bytes, const PlyHeader& ply, const std::string& path)
      : bytes_(bytes), at_(ply.body), ascii_(ply.format == "ascii"), swap_(ply.format == "binary_big_endian"),
        path_(path) {}
  double Next(const std::string& type) {
    if (ascii_) return NextWord();
    const int size = PlyTypeBytes(type);
    if (at_ + size > bytes_.size()) throw Error(Cat(path_, ": PLY data ends early (truncated)"));
    unsigned char raw[8];
    std::memcpy(raw, bytes_.data() + at_, size);
    at_ += size;
    if (swap_) std::reverse(raw, raw + size);
    const auto as = [&](auto value) {
      std::memcpy(&value, raw, sizeof(value));
      return static_cast<double>(value);
    };
    if (type == "char" || type == "int8") return as(int8_t());
    if (type == "uchar" || type == "uint8") return as(uint8_t());
    if (type == "short" || type == "int16") return as(int16_t());
    if (type == "ushort" || type == "uint16") return as(uint16_t());
    if (type == "int" || type == "int32") return as(int32_t());
    if (type == "uint" || type == "uint32") return as(uint32_t());
    if (type == "float" || type == "float32") return as(float());
    return as(double());
  }

 private:
  double NextWord() {
    while (at_ < bytes_.size() && std::isspace(static_cast<unsigned char>(bytes_[at_]))) ++at_;
    if (at_ >= bytes_.size()) throw Error(Cat(path_, ": PLY data ends early (truncated)"));
    const char* start = bytes_.c_str() + at_;
    char* stop = nullptr;
    const double value = std::strtod(start, &stop);
    if (stop == start) throw Error(Cat(path_, ": PLY value '", std::string(start, std::min<size_t>(12, std::strlen(start))), "' is not a number"));
    at_ += stop - start;
    return value;
  }
  const std::string& bytes_;
  size_t at_;
  bool ascii_, swap_;
  std::string path_;
};

// A PLY file's vertex positions (x, y, z of the "vertex" element) and its faces (the "face" element's
// vertex_indices, polygons split into fans); other elements and properties are read past. Our own reader: assimp
// 5's binary PLY parser misreads faces of some files (a face of 0 or 1 indices, an index out of range) and then
// aborts in its triangulation.
TriangleMesh ReadPlyBody(const std::string& bytes, const PlyHeader& ply, const std::string& path) {
  PlyValues values(bytes, ply, path);
  TriangleMesh mesh;
  bool vertices_read = false;
  for (const PlyElement& element : ply.elements) {
    const auto find = [&](std::initializer_list<const char*> names) {
      for (size_t i = 0; i < element.properties.size(); ++i)
        for (const char* name : names)
          if (element.properties[i].name == name) return int(i);
      return -1;
    };
    const bool is_vertex = element.name == "vertex", is_face = element.name == "face";
    const int x = find({"x"}), y = find({"y"}), z = find({"z"}), indices = find({"vertex_indices", "vertex_index"});
    if (is_vertex && (x < 0 || y < 0 || z < 0)) throw Error(Cat(path, ": PLY vertex element without x, y and z"));
    if (is_face && indices < 0) throw Error(Cat(path, ": PLY face element without vertex_indices"));
    if (is_face && !vertices_read) throw Error(Cat(path, ": PLY faces before the vertices"));
    if (element.properties.empty()) continue;  // nothing to read, however many it declares
    std::vector<int> polygon;
    for (uint64_t e = 0; e < element.count; ++e) {
      Eigen::Vector3d position = Eigen::Vector3d::Zero();
      for (size_t p = 0; p < element.properties.size(); ++p) {
        const PlyProperty& property = element.properties[p];
        if (property.count_type.empty()) {
          const double value = values.Next(property.type);
          if (is_vertex && int(p) == x) position.x() = value;
          if (is_vertex && int(p) == y) position.y() = value;
          if (is_vertex && int(p) == z) position.z() = value;
          continue;
        }
        const double count = values.Next(property.count_type);
        // A list longer than the file could hold is malformed whatever its count type.
        if (!(count >= 0 && count <= double(bytes.size())) || count != std::floor(count))
          throw Error(Cat(path, ": PLY ", element.name, " ", e, " has a list of ", count, " values"));
        polygon.clear();
        for (uint64_t k = 0; k < uint64_t(count); ++k) {
          const double value = values.Next(property.type);
          if (!is_face || int(p) != indices) continue;
          if (value < 0 || value >= double(mesh.vertices.size()) || value != std::floor(value))
            throw Error(Cat(path, ": PLY face ", e, " names vertex ", value, " of ", mesh.vertices.size()));
          polygon.push_back(int(value));
        }
        for (size_t k = 2; k < polygon.size(); ++k) mesh.faces.emplace_back(polygon[0], polygon[k - 1], polygon[k]);
      }
      if (is_vertex) mesh.vertices.push_back(position.cast<float>());
    }
    if (is_vertex) vertices_read = true;
  }
  return mesh;
}

// Throws unless the data after the header can hold the element counts it declares.
void CheckPlyCounts(const std::string& bytes, const PlyHeader& ply, const std::string& path) {
  const std::string& format = ply.format;
  const size_t body = ply.body;
  // The counts a header declares must fit in what follows it: a reader sized by them (50 M vertices declared in
  // a file of ten lines) would allocate and loop for minutes before it found the file short.
  uint64_t needed = 0;
  for (const PlyElement& e : ply.elements) needed += e.count * (format == "ascii" ? e.properties.size() : e.MinBytes());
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
    for (const PlyElement& e : ply.elements) declared += Cat(declared.empty() ? "" : ", ", e.count, " ", e.name);
    throw Error(Cat(path, ": its header declares ", declared, " but the file holds too little data for them (",
                    format == "ascii" ? "values" : "bytes", ": ", available, " of at least ", needed,
                    "); truncated or not a mesh"));
  }
}

}  // namespace

void CheckPlyHeader(const std::string& bytes, const std::string& path) {
  CheckPlyCounts(bytes, ParsePlyHeader(bytes, path), path);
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

TriangleMesh ParsePly(const std::string& bytes, const std::string& path) {
  const PlyHeader ply = ParsePlyHeader(bytes, path);
  CheckPlyCounts(bytes, ply, path);
  return ReadPlyBody(bytes, ply, path);
}

TriangleMesh LoadMesh(const std::string& path) {
  const std::string extension = LowercaseExtension(path);
  if (extension != ".ply" && extension != ".stl" && extension != ".obj")
    throw Error(Cat(path, ": a mesh must be STL, OBJ or PLY (.stl, .obj, .ply; got '", extension, "')"));
  TriangleMesh mesh;
  if (extension == ".ply") {
    mesh = ParsePly(ReadFile(path), path);
  } else {
    constexpr unsigned kSteps = aiProcess_Triangulate | aiProcess_PreTransformVertices;
    Assimp::Importer importer;
    const aiScene* scene = nullptr;
    if (extension == ".obj") {
      scene = importer.ReadFile(path, kSteps);  // from disk: an OBJ may name material files beside it
    } else {
      // An STL is read once: its header's count is checked on the bytes assimp then parses.
      const std::string bytes = ReadFile(path);
      CheckStlHeader(bytes, path);
      scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(), kSteps, "stl");
    }
    if (!scene || !scene->mRootNode) throw Error(Cat(path, ": cannot load mesh (", importer.GetErrorString(), ")"));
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

void SaveStl(const TriangleMesh& mesh, const std::string& path) {
  mesh.Check(path);
  std::string bytes(80, ' ');
  bytes.replace(0, 27, "ddvnb surface, world mm    ");
  const uint32_t count = static_cast<uint32_t>(mesh.faces.size());
  bytes.append(reinterpret_cast<const char*>(&count), 4);
  for (const Eigen::Vector3i& f : mesh.faces) {
    const Eigen::Vector3f &a = mesh.vertices[f[0]], &b = mesh.vertices[f[1]], &c = mesh.vertices[f[2]];
    const Eigen::Vector3f normal = (b - a).cross(c - a).normalized();
    for (const Eigen::Vector3f* v : {&normal, &a, &b, &c}) bytes.append(reinterpret_cast<const char*>(v->data()), 12);
    bytes.append(2, '\0');
  }
  WriteFileAtomically(path, bytes);
}

}  // namespace ddvnb
