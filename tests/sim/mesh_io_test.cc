#include "sim/mesh_io.h"

#include <cstring>
#include <fstream>

#include <gtest/gtest.h>

#include "core/atomic_file.h"

#include "tests/sim/test_meshes.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

TEST(MeshIo, PlyRoundTripIsExact) {
  testing::TempDir dir;
  const TriangleMesh mesh = testing::Tube(3.25, -1, 7.5, 12, 3);
  SavePly(mesh, dir.Path("tube.ply"));
  const TriangleMesh back = LoadMesh(dir.Path("tube.ply"));
  ASSERT_EQ(back.vertices.size(), mesh.vertices.size());
  ASSERT_EQ(back.faces.size(), mesh.faces.size());
  for (size_t i = 0; i < mesh.vertices.size(); ++i) EXPECT_EQ(back.vertices[i], mesh.vertices[i]);
  for (size_t i = 0; i < mesh.faces.size(); ++i) EXPECT_EQ(back.faces[i], mesh.faces[i]);
}

// A big mesh, as a CT segmentation's, round trips too: assimp 5's binary PLY reader misread faces of such files of
// our own (a face of 0 or 1 indices) and aborted.
TEST(MeshIo, ALargeBinaryPlyRoundTripsExactly) {
  testing::TempDir dir;
  TriangleMesh grid;  // 200 x 200 vertices, each at its own position; 79202 faces
  const int n = 200;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) grid.vertices.emplace_back(0.37f * i, 0.41f * j, 0.001f * ((i * 7 + j * 13) % 97));
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j + 1 < n; ++j) {
      const int a = i * n + j, b = a + 1, c = a + n, d = c + 1;
      grid.faces.emplace_back(a, b, d);
      grid.faces.emplace_back(a, d, c);
    }
  SavePly(grid, dir.Path("grid.ply"));
  const TriangleMesh back = LoadMesh(dir.Path("grid.ply"));
  ASSERT_EQ(back.vertices.size(), grid.vertices.size());
  ASSERT_EQ(back.faces.size(), grid.faces.size());
  EXPECT_TRUE(back.vertices == grid.vertices);
  EXPECT_TRUE(back.faces == grid.faces);
}

// Written by other tools: ASCII with a quad (split into a fan) and extra properties; big-endian doubles with a
// uint index list and an element the reader does not know.
TEST(MeshIo, PlyOfOtherToolsIsReadByItsHeader) {
  testing::TempDir dir;
  WriteFileAtomically(dir.Path("quad.ply"),
                      "ply\nformat ascii 1.0\ncomment from a CAD tool\nelement vertex 5\nproperty float x\n"
                      "property float y\nproperty float z\nproperty uchar red\nelement face 2\n"
                      "property list uchar int vertex_indices\nproperty int flags\nend_header\n"
                      "0 0 0 9\n1 0 0 9\n1 1 0 9\n0 1 0 9\n0.5 0.5 1 9\n4 0 1 2 3 7\n3 0 1 4 7\n");
  const TriangleMesh quad = LoadMesh(dir.Path("quad.ply"));
  ASSERT_EQ(quad.vertices.size(), 5u);
  ASSERT_EQ(quad.faces.size(), 3u);
  EXPECT_EQ(quad.faces[0], Eigen::Vector3i(0, 1, 2));
  EXPECT_EQ(quad.faces[1], Eigen::Vector3i(0, 2, 3));
  EXPECT_EQ(quad.faces[2], Eigen::Vector3i(0, 1, 4));
  EXPECT_EQ(quad.vertices[4], Eigen::Vector3f(0.5f, 0.5f, 1.0f));

  std::string big = "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
                    "property double z\nelement material 1\nproperty short shininess\nelement face 1\n"
                    "property list uchar uint vertex_index\nend_header\n";
  const auto put = [&](const void* value, int bytes) {
    const char* raw = static_cast<const char*>(value);
    for (int k = bytes - 1; k >= 0; --k) big.push_back(raw[k]);  // this machine is little-endian
  };
  for (double v : {0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 3.0, -1.5}) put(&v, 8);
  const int16_t shininess = 5;
  put(&shininess, 2);
  big.push_back(3);
  for (uint32_t index : {0u, 1u, 2u}) put(&index, 4);
  WriteFileAtomically(dir.Path("big.ply"), big);
  const TriangleMesh triangle = LoadMesh(dir.Path("big.ply"));
  ASSERT_EQ(triangle.faces.size(), 1u);
  EXPECT_EQ(triangle.faces[0], Eigen::Vector3i(0, 1, 2));
  EXPECT_EQ(triangle.vertices[2], Eigen::Vector3f(0, 3, -1.5f));

  WriteFileAtomically(dir.Path("index.ply"), "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                            "property float y\nproperty float z\nelement face 1\n"
                                            "property list uchar int vertex_indices\nend_header\n"
                                            "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n");
  EXPECT_ERROR_MENTIONS(LoadMesh(dir.Path("index.ply")), "index.ply", "face 0 names vertex 3 of 3");
  WriteFileAtomically(dir.Path("noxyz.ply"), "ply\nformat ascii 1.0\nelement vertex 1\nproperty float u\n"
                                            "end_header\n0\n");
  EXPECT_ERROR_MENTIONS(LoadMesh(dir.Path("noxyz.ply")), "noxyz.ply", "without x, y and z");
  WriteFileAtomically(dir.Path("word.ply"), "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                                           "property float y\nproperty float z\nend_header\n0 zero 0\n");
  EXPECT_ERROR_MENTIONS(LoadMesh(dir.Path("word.ply")), "word.ply", "not a number");
}

TEST(MeshIo, StlVerticesAreWeldedIntoAClosedSurface) {
  // STL repeats each vertex per face; after welding the tetrahedron is watertight again.
  testing::TempDir dir;
  const TriangleMesh tet = testing::Tetrahedron();
  std::ofstream stl(dir.Path("tet.stl"));
  stl << "solid tet\n";
  for (const Eigen::Vector3i& f : tet.faces) {
    stl << "facet normal 0 0 0\nouter loop\n";
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3f& v = tet.vertices[f[k]];
      stl << "vertex " << v.x() << " " << v.y() << " " << v.z() << "\n";
    }
    stl << "endloop\nendfacet\n";
  }
  stl << "endsolid tet\n";
  stl.close();
  const TriangleMesh mesh = LoadMesh(dir.Path("tet.stl"));
  EXPECT_EQ(mesh.vertices.size(), 4u);
  EXPECT_EQ(mesh.faces.size(), 4u);
  EXPECT_TRUE(AnalyzeTopology(mesh).Manifold());
}

TEST(MeshIo, BadMeshesAreClearErrors) {
  testing::TempDir dir;
  std::ofstream(dir.Path("points.obj")) << "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  EXPECT_ERROR_MENTIONS(LoadMesh(dir.Path("points.obj")), "points.obj");
  std::ofstream(dir.Path("nan.obj")) << "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n";
  EXPECT_ERROR_MENTIONS(LoadMesh(dir.Path("nan.obj")), "nan.obj", "not finite");
  std::ofstream(dir.Path("garbage.ply")) << "this is not a mesh\n";
  EXPECT_ERROR_MENTIONS(LoadMesh(dir.Path("garbage.ply")), "garbage.ply");
  EXPECT_ERROR_MENTIONS(LoadMesh(dir.Path("absent.stl")), "absent.stl");
  std::ofstream(dir.Path("tet.off")) << "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 3\n3 0 2 3\n3 1 2 3\n";
  EXPECT_ERROR_MENTIONS(LoadMesh(dir.Path("tet.off")), "tet.off", "STL, OBJ or PLY");
}

// A header that declares 50 M vertices and 100 M faces over ten lines of data hung render inside assimp's reader.
TEST(MeshIo, APlyHeaderThatDeclaresMoreThanTheFileHoldsIsRefusedAtOnce) {
  testing::TempDir dir;
  const std::string header = "ply\nformat ascii 1.0\nelement vertex 50000000\nproperty float x\nproperty float y\n"
                             "property float z\nelement face 100000000\nproperty list uchar int vertex_indices\n"
                             "end_header\n";
  std::string data;
  for (int i = 0; i < 10; ++i) data += "0 0 0\n";
  std::ofstream(dir.Path("lies.ply")) << header << data;
  EXPECT_ERROR_MENTIONS(LoadMesh(dir.Path("lies.ply")), "lies.ply", "50000000 vertex, 100000000 face",
                        "too little data");
  // Binary: 12 bytes a vertex, at least 1 a face.
  std::string binary = "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                       "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
  EXPECT_ERROR_MENTIONS(CheckPlyHeader(binary + std::string(4 * 12 + 3, '\0'), "short.ply"), "short.ply",
                        "bytes: 51 of at least 52");
  EXPECT_NO_THROW(CheckPlyHeader(binary + std::string(4 * 12 + 4, '\0'), "enough.ply"));
  EXPECT_ERROR_MENTIONS(CheckPlyHeader("ply\nformat ascii 1.0\nelement vertex lots\nend_header\n", "count.ply"),
                        "count.ply", "no count");
  EXPECT_ERROR_MENTIONS(CheckPlyHeader("ply\nformat ascii 1.0\nelement vertex 3\n", "open.ply"), "open.ply",
                        "no end_header");
  // A binary STL that declares a million triangles in 134 bytes.
  std::string stl(84 + 50, '\0');
  const uint32_t declared = 1000000;
  std::memcpy(&stl[80], &declared, 4);
  EXPECT_ERROR_MENTIONS(CheckStlHeader(stl, "lies.stl"), "lies.stl", "declares 1000000 triangles", "has 134");
  const uint32_t one = 1;
  std::memcpy(&stl[80], &one, 4);
  EXPECT_NO_THROW(CheckStlHeader(stl, "one.stl"));
  EXPECT_NO_THROW(CheckStlHeader("solid x\nendsolid x\n", "ascii.stl"));
  // The project's own PLY passes.
  SavePly(testing::Tube(3.25, -1, 7.5, 12, 3), dir.Path("tube.ply"));
  EXPECT_NO_THROW(CheckPlyHeader(ReadFile(dir.Path("tube.ply")), "tube.ply"));
}

}  // namespace
}  // namespace ddvnb
